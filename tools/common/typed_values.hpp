#pragma once
/// \file typed_values.hpp
/// The tools' checks of typed values, after CLI11 has parsed them:
///  - refuseSilentDefaults: a typed value is never silently replaced by a default. CLI11 accepts
///    `--report ""` or `--beta 0`, and the tools use "" and 0 internally to mean "not given";
///    throws std::invalid_argument naming the first option given an empty value, or given 0 where
///    0 would mean its default.
///  - parseErrorLine: the one line for a value CLI11 could not convert, saying what the option
///    takes (`--sphere-count 1e8` or `--terms 2e9` is not an integer the option can hold; CLI11
///    says only "Could not convert").
///
///   try { app.parse(argc, argv); } catch (const CLI::ParseError& e) { fail(parseErrorLine(app, e)); }
///   poresph::cli::refuseSilentDefaults(app, {"--beta", "--dt"});
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace poresph::cli {

inline void refuseSilentDefaults(const CLI::App& app, std::initializer_list<const char*> zero_is_default) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0 || opt->get_type_size() == 0) continue;  // not given, or a flag
    for (const std::string& v : opt->results())
      if (v.find_first_not_of(" \t") == std::string::npos)
        throw std::invalid_argument(opt->get_name() + ": empty value (leave the option out for its default)");
  }
  for (const char* name : zero_is_default) {
    const CLI::Option* opt = app.get_option_no_throw(name);
    if (!opt || opt->count() == 0) continue;
    for (const std::string& v : opt->results()) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end != v.c_str() && x == 0.0)
        throw std::invalid_argument(std::string(name) + " = " + v +
                                    ": must be > 0 (0 would mean its default: leave the option out for that)");
    }
  }
}

inline std::string parseErrorLine(const CLI::App& app, const CLI::ParseError& e) {
  const std::string what = e.what();
  const std::string prefix = "Could not convert: ";
  if (!dynamic_cast<const CLI::ConversionError*>(&e) || what.rfind(prefix, 0) != 0) return what;
  const std::string rest = what.substr(prefix.size());  // "NAME = VALUE"
  const CLI::Option* opt = app.get_option_no_throw(rest.substr(0, rest.find(" = ")));
  if (!opt) return what;
  const std::string type = opt->get_type_name();
  const bool integer = type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0;
  return rest + (integer ? ": not an integer this option can hold (write it in digits: 100000000, not 1e8)"
                         : ": not a number");
}

}  // namespace poresph::cli
