#include "skein/experiment/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "skein/experiment/result_text.hpp"
#include "skein/framework/error.hpp"
#include "text_format.hpp"

namespace skein {

namespace fs = std::filesystem;
// Ordered: summary.json's metrics stay in the plugin's order.
using Json = nlohmann::ordered_json;

namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Builds an ordered document from the parser's events, appending each object member in
// the order read. nlohmann's own builder looks every key up first, and in an ordered
// object that lookup is a scan: 100 000 per-agent metrics took about 9 s an object.
// summary.json is skein's own output, whose keys are unique; a repeated key would be
// kept twice, and lookups find the first.
class OrderedJsonBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool value) { return add(Json(value)); }
  bool number_integer(number_integer_t value) { return add(Json(value)); }
  bool number_unsigned(number_unsigned_t value) { return add(Json(value)); }
  bool number_float(number_float_t value, const string_t& /*text*/) { return add(Json(value)); }
  bool string(string_t& value) { return add(Json(std::move(value))); }
  bool binary(binary_t& value) { return add(Json::binary(std::move(value))); }
  bool start_object(std::size_t /*elements*/) { return open(Json::object()); }
  bool start_array(std::size_t /*elements*/) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(string_t& name) {
    key_ = std::move(name);
    return true;
  }
  bool parse_error(std::size_t /*position*/, const std::string& /*token*/,
                   const nlohmann::detail::exception& error) {
    error_ = error.what();
    return false;
  }

  Json& document() { return root_; }
  const std::string& error() const { return error_; }

 private:
  // Places the value in the innermost open container (or as the document) and returns it.
  Json* place(Json value) {
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Json& into = *open_.back();
    if (into.is_array()) {
      into.push_back(std::move(value));
      return &into.back();
    }
    // Appends without the ordered map's lookup; the open containers stay valid, because
    // nothing is appended to an object while one of its members is still open.
    return &into.get_ref<Json::object_t&>().emplace_back(std::move(key_), std::move(value)).second;
  }
  bool add(Json value) {
    place(std::move(value));
    return true;
  }
  bool open(Json container) {
    open_.push_back(place(std::move(container)));
    return true;
  }
  bool close() {
    open_.pop_back();
    return true;
  }

  Json root_;
  std::vector<Json*> open_;
  std::string key_;
  std::string error_;
};

Json read_json(const fs::path& file) {
  const std::string text = read_text(file);
  OrderedJsonBuilder builder;
  if (!Json::sax_parse(text, &builder)) {
    throw InputError(file.string() + ": not valid JSON (" + builder.error() + ")");
  }
  return std::move(builder.document());
}

// `code` and **strong** inside one line of markdown, the rest escaped.
std::string inline_markdown(const std::string& line) {
  std::string out;
  bool code = false;
  bool strong = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && line.compare(i, 2, "**") == 0) {
      out += strong ? "</strong>" : "<strong>";
      strong = !strong;
      ++i;
    } else {
      out += escape(std::string(1, line[i]));
    }
  }
  if (code) out += "</code>";
  if (strong) out += "</strong>";
  return out;
}

std::vector<std::string> table_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {  // past the leading '|'
    if (row[i] == '|') {
      const auto first = cell.find_first_not_of(' ');
      const auto last = cell.find_last_not_of(' ');
      cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return cells;
}

// The markdown skein writes (compare.md): headings, paragraphs and pipe tables.
std::string markdown_to_html(const std::string& markdown) {
  std::istringstream in(markdown);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  std::string paragraph;
  const auto flush = [&] {
    if (!paragraph.empty()) out += "<p>" + paragraph + "</p>\n";
    paragraph.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.empty()) {
      flush();
    } else if (line.rfind('#', 0) == 0) {
      flush();
      const std::size_t level = std::min<std::size_t>(line.find_first_not_of('#'), 6);
      const std::string tag = "h" + std::to_string(level);
      out += "<" + tag + ">" + inline_markdown(line.substr(std::min(level + 1, line.size()))) +
             "</" + tag + ">\n";
    } else if (line.rfind('|', 0) == 0) {
      flush();
      out += "<table>\n";
      bool header = true;
      for (; i < lines.size() && lines[i].rfind('|', 0) == 0; ++i) {
        if (lines[i].rfind("|---", 0) == 0) continue;  // the separator row
        out += "<tr>";
        for (const auto& cell : table_cells(lines[i])) {
          out += (header ? "<th>" : "<td>") + inline_markdown(cell) + (header ? "</th>" : "</td>");
        }
        out += "</tr>\n";
        header = false;
      }
      --i;
      out += "</table>\n";
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + inline_markdown(line);
    }
  }
  flush();
  return out;
}

std::string json_text(const Json& value) {
  if (value.is_null()) return "n/a";
  if (value.is_number_integer()) return value.dump();  // seeds and counts in full
  if (value.is_number()) return text::shortest(value.get<double>());
  return value.is_string() ? value.get<std::string>() : value.dump();
}

std::string row(const std::string& key, const std::string& value) {
  return "<tr><th>" + escape(key) + "</th><td>" + value + "</td></tr>\n";
}

// The figures figures/figures.json lists and the directory holds.
std::string figures_html(const fs::path& directory) {
  const fs::path manifest = directory / "figures" / "figures.json";
  if (!fs::is_regular_file(manifest)) {
    return "<p class=\"note\">No figures yet: <code>skein plot</code> on this directory draws "
           "them (it needs Debian's python3-matplotlib).</p>\n";
  }
  const Json list = read_json(manifest);
  if (!list.is_array()) throw InputError(manifest.string() + ": expected a list of figures");
  std::string out;
  for (const auto& entry : list) {
    if (!entry.is_object() || !entry.contains("file") || !entry["file"].is_string()) {
      throw InputError(manifest.string() + ": every figure needs a \"file\"");
    }
    const std::string stem = entry["file"].get<std::string>();
    const std::string caption = entry.value("caption", std::string());
    const std::string png = "figures/" + stem + ".png";
    const std::string svg = "figures/" + stem + ".svg";
    if (!fs::is_regular_file(directory / png)) continue;  // listed but not drawn
    out += "<figure><img src=\"" + escape(png) + "\" alt=\"" + escape(caption) + "\">";
    out += "<figcaption>" + escape(caption);
    if (fs::is_regular_file(directory / svg)) {
      out += " <a href=\"" + escape(svg) + "\">SVG</a>";
    }
    out += "</figcaption></figure>\n";
  }
  return out.empty() ? "<p class=\"note\">The plot drew no figures for this directory.</p>\n" : out;
}

std::string links(const fs::path& directory, const std::vector<std::string>& files) {
  std::string out = "<p>";
  bool first = true;
  for (const auto& file : files) {
    if (!fs::exists(directory / file)) continue;
    out += std::string(first ? "" : " · ") + "<a href=\"" + escape(file) + "\">" + escape(file) +
           "</a>";
    first = false;
  }
  return out + "</p>\n";
}

std::string page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         escape(title) +
         "</title>\n<style>\n"
         "body { font-family: sans-serif; max-width: 70em; margin: 2em auto; padding: 0 1em; "
         "color: #222; }\n"
         "table { border-collapse: collapse; margin: 1em 0; }\n"
         "th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }\n"
         "th { background: #f4f4f4; }\n"
         "pre { background: #f8f8f8; border: 1px solid #ddd; padding: 0.8em; overflow-x: auto; "
         "}\n"
         "figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #eee; }\n"
         "figcaption { font-size: 0.9em; color: #444; }\n"
         ".note { color: #666; }\n"
         ".lede { font-size: 1.1em; color: #444; }\n"
         "table.metrics td.value { white-space: nowrap; }\n"
         "table.results { font-size: 1.1em; }\n"
         "code.metric { color: #888; font-size: 0.8em; }\n"
         "</style>\n</head>\n<body>\n" +
         body + "</body>\n</html>\n";
}

std::string spread(const Json& s) {
  if (!s.is_object()) return "n/a";
  const auto ms = [&](const char* key) {
    if (!s.contains(key) || !s[key].is_number()) return std::string("n/a");
    return text::fixed(s[key].get<double>() * 1e3, 2);
  };
  return "median " + ms("median") + " ms, p95 " + ms("p95") + " ms, max " + ms("max") + " ms";
}

double value_or_nan(const Json& value) {
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

std::string text_or_empty(const Json& entry, const char* key) {
  return entry.contains(key) && entry[key].is_string() ? entry[key].get<std::string>() : "";
}

// summary.json's "headline" (headline.hpp), in words; empty for a summary without one.
std::string results_html(const Json& s) {
  if (!s.contains("headline") || !s["headline"].is_array() || s["headline"].empty()) return "";
  std::string out =
      "<h2>Results</h2>\n<table class=\"results\">\n"
      "<tr><th>result</th><th>value</th><th>what it means</th><th>metric</th></tr>\n";
  for (const auto& entry : s["headline"]) {
    if (!entry.is_object()) continue;
    HeadlineResult result;
    result.label = text_or_empty(entry, "label");
    result.value = value_or_nan(entry.value("value", Json()));
    result.unit = text_or_empty(entry, "unit");
    if (entry.contains("digits") && entry["digits"].is_number_integer()) {
      result.digits = entry["digits"].get<int>();
    }
    if (entry.contains("if_null")) result.if_null = text_or_empty(entry, "if_null");
    result.note = text_or_empty(entry, "note");
    result.metric = text_or_empty(entry, "metric");
    out += "<tr><th>" + escape(result.label) + "</th><td class=\"value\">" +
           escape(headline_value_text(result)) + "</td><td>" + escape(result.note) +
           "</td><td><code class=\"metric\">" + escape(result.metric) + "</code></td></tr>\n";
  }
  return out + "</table>\n";
}

// Every metric in the plugin's order, rounded for reading, with its meaning.
std::string metrics_html(const Json& s) {
  if (!s.contains("metrics") || !s["metrics"].is_object() || s["metrics"].empty()) return "";
  // Looked up by name once: an ordered object's lookup is a scan.
  std::unordered_map<std::string, std::string> meaning_of;
  if (s.contains("metric_meanings") && s["metric_meanings"].is_object()) {
    for (const auto& [name, meaning] : s["metric_meanings"].items()) {
      if (meaning.is_string()) meaning_of.emplace(name, meaning.get<std::string>());
    }
  }
  std::string out =
      "<h2>All metrics</h2>\n<p class=\"note\">In the plugin's order, rounded for reading; "
      "<code>summary.json</code> holds the exact values (<code>null</code> where undefined).</p>\n"
      "<table class=\"metrics\">\n<tr><th>metric</th><th>value</th><th>meaning</th></tr>\n";
  for (const auto& [name, value] : s["metrics"].items()) {
    const auto found = meaning_of.find(name);
    const std::string meaning = found != meaning_of.end() ? found->second : "";
    out += "<tr><th><code>" + escape(name) + "</code></th><td class=\"value\">" +
           escape(metric_value_text(value_or_nan(value))) + "</td><td>" + escape(meaning) +
           "</td></tr>\n";
  }
  return out + "</table>\n";
}

std::string run_page(const fs::path& directory) {
  const fs::path summary_file = directory / "summary.json";
  const Json s = read_json(summary_file);
  if (!s.is_object() || !s.contains("scenario")) {
    throw InputError(summary_file.string() + ": not a run summary (no \"scenario\")");
  }
  const std::string name = json_text(s["scenario"]);
  std::string body = "<h1>Run: " + escape(name) + "</h1>\n";
  body += "<p class=\"lede\">" +
          escape(json_text(s.value("agents", Json())) + " agents, " +
                 json_text(s.value("duration_s", Json())) + " s simulated; plugin " +
                 json_text(s.value("plugin", Json())) + ", solver " +
                 json_text(s.value("solver", Json())) + ", seed " +
                 json_text(s.value("seed", Json()))) +
          "</p>\n";
  body += results_html(s);
  body += "<h2>Figures</h2>\n" + figures_html(directory);
  body += metrics_html(s);
  body += "<h2>Run</h2>\n<table>\n";
  body += row("plugin", escape(json_text(s.value("plugin", Json()))));
  std::string solver = escape(json_text(s.value("solver", Json())));
  if (s.contains("solver_options") && !s["solver_options"].empty()) {
    solver += " <code>" + escape(s["solver_options"].dump()) + "</code>";
  }
  body += row("solver", solver);
  body += row("seed", escape(json_text(s.value("seed", Json()))));
  body += row("agents", escape(json_text(s.value("agents", Json()))));
  if (s.contains("horizon") && s["horizon"].is_object()) {
    body += row("horizon", escape(json_text(s["horizon"].value("steps", Json())) + " x " +
                                  json_text(s["horizon"].value("dt_s", Json())) + " s"));
  }
  body += row("simulated", escape(json_text(s.value("duration_s", Json())) + " s, base period " +
                                  json_text(s.value("base_period_s", Json())) + " s"));
  body += row("network", escape(json_text(s.value("network", Json()))));
  const auto wall = s.value("wall_time_s", Json());
  body += row("wall time", escape(wall.is_number() ? text::fixed(wall.get<double>(), 2) + " s"
                                                   : json_text(wall)));
  body += row("one local solve", escape(spread(s.value("solve_time_per_agent_s", Json()))));
  body += row("decision step", escape(spread(s.value("decision_step_time_s", Json()))));
  body += row("loop's own work a decision step",
              escape(spread(s.value("loop_time_per_decision_step_s", Json()))));
  if (s.contains("decisions") && s["decisions"].is_object()) {
    const auto& d = s["decisions"];
    body += row("solves", escape(json_text(d.value("solves", Json())) + ", failed " +
                                 json_text(d.value("failed", Json())) + ", fell back " +
                                 json_text(d.value("fell_back", Json()))));
  }
  body += "</table>\n";
  body +=
      "<p>Reproduce with</p>\n<pre>" + escape(json_text(s.value("command", Json()))) + "</pre>\n";
  body += "<h2>Files</h2>\n" +
          links(directory, {"summary.json", "scenario.yaml", "trajectories.csv", "controls.csv",
                            "metrics.csv", "solver_stats.csv", "step_times.csv", "events.csv"});
  body += "<h2>Scenario as run</h2>\n<pre>" + escape(read_text(directory / "scenario.yaml")) +
          "</pre>\n";
  return page("skein run: " + name, body);
}

std::string compare_page(const fs::path& directory) {
  const std::string markdown = read_text(directory / "compare.md");
  // The page's title is compare.md's first heading ("Comparison: <scenario>").
  std::string title = "skein compare";
  if (markdown.rfind("# ", 0) == 0) title += " - " + markdown.substr(2, markdown.find('\n') - 2);
  std::string body = markdown_to_html(markdown);
  body += "<h2>Figures</h2>\n" + figures_html(directory);
  body += "<h2>Runs</h2>\n<ul>\n";
  const std::vector<fs::path> runs = compare_runs(directory);
  for (const auto& run : runs) {
    const std::string name = run.filename().string();
    const std::string report = "runs/" + name + "/report.html";
    body += "<li>" +
            (fs::is_regular_file(directory / report)
                 ? "<a href=\"" + escape(report) + "\">" + escape(name) + "</a>"
                 : escape(name)) +
            "</li>\n";
  }
  body += "</ul>\n";
  body += links(directory, {"compare.md", "compare.csv", "compare_curve.csv"});
  if (!runs.empty() && fs::is_regular_file(runs.front() / "scenario.yaml")) {
    body += "<h2>Scenario</h2>\n<p>As run for " + escape(runs.front().filename().string()) +
            "; each run's directory holds its own, with its solver and seed.</p>\n<pre>" +
            escape(read_text(runs.front() / "scenario.yaml")) + "</pre>\n";
  }
  return page(title, body);
}

}  // namespace

std::vector<fs::path> compare_runs(const fs::path& compare_directory) {
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(compare_directory / "runs")) {
    if (entry.is_directory()) runs.push_back(entry.path());
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

OutputKind output_kind(const fs::path& directory) {
  if (!fs::is_directory(directory)) {
    throw InputError(directory.string() + ": not a directory");
  }
  const auto require = [&](const std::vector<std::string>& files, const std::string& what) {
    std::string missing;
    for (const auto& file : files) {
      if (!fs::exists(directory / file)) missing += (missing.empty() ? "" : ", ") + file;
    }
    if (!missing.empty()) {
      throw InputError(directory.string() + ": an incomplete " + what + " directory (no " +
                       missing + ")");
    }
  };
  if (fs::is_regular_file(directory / "compare.csv")) {
    require({"compare.md", "compare_curve.csv", "runs"}, "compare");
    return OutputKind::compare;
  }
  if (fs::is_regular_file(directory / "summary.json")) {
    require({"trajectories.csv", "scenario.yaml"}, "run");
    return OutputKind::run;
  }
  if (fs::is_regular_file(directory / "problems.csv")) {
    throw InputError(directory.string() +
                     ": a compare-problems directory, whose results are problems.md; its "
                     "reference run is a run directory: " +
                     (directory / "reference").string());
  }
  throw InputError(directory.string() +
                   ": neither a run directory (summary.json) nor a compare directory "
                   "(compare.csv)");
}

void write_report(const fs::path& directory) {
  const OutputKind kind = output_kind(directory);
  const std::string html = kind == OutputKind::run ? run_page(directory) : compare_page(directory);
  const fs::path target = directory / "report.html";
  const fs::path staging = directory / (".report.html.tmp-" + std::to_string(::getpid()));
  try {
    {
      std::ofstream out(staging);
      out << html;
      if (!out) throw Error("failed writing " + staging.string());
    }
    fs::rename(staging, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(staging, ignored);
    throw;
  }
}

}  // namespace skein
