// `brdfbake models`: every model a library may name, its parameters, defaults and ranges.
#include <cmath>
#include <cstdio>

#include "brdfbake/compiler/model_catalogue.h"
#include "commands.h"

namespace brdfbake::cli {
namespace {

std::string default_text(const compiler::NumericParameter& p) {
  if (!std::isnan(p.default_value)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", p.default_value);
    return buf;
  }
  return "-";
}

void print_numeric(const compiler::NumericParameter& p, const char* indent) {
  char range[48];
  std::snprintf(range, sizeof range, "[%g, %g]", p.lo, p.hi);
  std::printf("%s%-12s %-8s %-16s %s\n", indent, p.name.c_str(), default_text(p).c_str(), range, p.doc.c_str());
}

// "`name` default" for the Markdown table ("`name`" alone where the default copies another).
std::string markdown_parameter(const std::string& name, const std::string& default_value) {
  return "`" + name + "`" + (default_value == "-" || default_value.empty() ? "" : " " + default_value);
}

}  // namespace

int run_models_markdown() {
  std::printf("| model | what it is | parameters and defaults | energy |\n|---|---|---|---|\n");
  for (const compiler::ModelTable& t : compiler::model_tables()) {
    std::string params;
    auto add = [&](const std::string& text) { params += (params.empty() ? "" : ", ") + text; };
    for (const auto& p : t.numeric) add(markdown_parameter(p.name, default_text(p)));
    for (const auto& p : t.text) add(markdown_parameter(p.name, p.default_value));
    if (!t.lobe.empty()) {
      std::string lobe;
      for (const auto& p : t.lobe) lobe += (lobe.empty() ? "" : ", ") + markdown_parameter(p.name, default_text(p));
      add("`lobes`: list of {" + lobe + "}");
    }
    std::printf("| `%s` | %s | %s | %s |\n", t.id.c_str(), t.doc.c_str(), params.c_str(), t.energy.c_str());
  }
  return 0;
}

int run_models() {
  for (const compiler::ModelTable& t : compiler::model_tables()) {
    std::printf("%s: %s\n", t.id.c_str(), t.doc.c_str());
    for (const auto& p : t.numeric) print_numeric(p, "  ");
    for (const auto& p : t.text) {
      std::string choices;
      for (const auto& c : p.choices) choices += (choices.empty() ? "" : "|") + c;
      std::printf("  %-12s %-8s %-16s %s\n", p.name.c_str(), p.default_value.empty() ? "-" : p.default_value.c_str(),
                  choices.empty() ? "(path)" : choices.c_str(), p.doc.c_str());
    }
    if (!t.lobe.empty()) {
      std::printf("  lobes        list of objects, each:\n");
      for (const auto& p : t.lobe) print_numeric(p, "    ");
    }
  }
  return 0;
}

}  // namespace brdfbake::cli
