// report_field: prints fields of a sphdiff report.json (or any JSON file) for shell pipelines,
// so the study scripts need neither jq nor python.
//
//   report_field report.json tau r2 steady.tau     ->  1.7612,0.9981,1.7433
//   report_field --series report.json              ->  tv,tau,r2 lines of the "series" array
//
// A key is a dotted path ("a.b.c"; a numeric part indexes an array). A missing key or a null
// prints as "nan" so that a CSV row keeps its columns; strings print unquoted; numbers with
// 10 significant digits. Exit 2 with one line on stderr for an unreadable or invalid file.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

using nlohmann::json;

const json* lookup(const json& root, const std::string& path) {
  const json* node = &root;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = path.find('.', begin);
    const std::string part = path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (node->is_object()) {
      auto it = node->find(part);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else if (node->is_array() && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos) {
      const std::size_t i = std::stoul(part);
      if (i >= node->size()) return nullptr;
      node = &(*node)[i];
    } else {
      return nullptr;
    }
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return node;
}

std::string text(const json* v) {
  if (!v || v->is_null()) return "nan";
  if (v->is_string()) return v->get<std::string>();
  if (v->is_boolean()) return v->get<bool>() ? "1" : "0";
  if (v->is_number_integer() || v->is_number_unsigned()) return v->dump();
  if (v->is_number_float()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", v->get<double>());
    return buf;
  }
  return v->dump();  // arrays and objects: compact JSON
}

json load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error("'" + path + "' is not valid JSON: " + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string first = argc > 1 ? argv[1] : "";
    if (argc < 3 && first != "--help") throw std::runtime_error("usage: report_field FILE KEY... | --series FILE");
    if (first == "--help") {
      std::cout << "usage: report_field FILE KEY...   (comma-separated values, 'nan' if missing)\n"
                   "       report_field --series FILE (tv,tau,r2 per line of the report's series)\n";
      return 0;
    }
    if (first == "--series") {
      const json root = load(argv[2]);
      const json* s = lookup(root, "series");
      if (!s || !s->is_array()) throw std::runtime_error(std::string("'") + argv[2] + "' has no 'series' array");
      for (const json& e : *s)
        std::cout << text(lookup(e, "tv")) << ',' << text(lookup(e, "tau")) << ',' << text(lookup(e, "r2")) << '\n';
      return 0;
    }
    const json root = load(first);
    for (int i = 2; i < argc; ++i) std::cout << (i > 2 ? "," : "") << text(lookup(root, argv[i]));
    std::cout << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "report_field: " << e.what() << '\n';
    return 2;
  }
}
