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

}  // namespace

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
