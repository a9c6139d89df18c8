#include "common/core/topic_filter.hpp"

#include "common/core/error.hpp"

namespace argus {
namespace {
std::regex compile(const std::string& expr, const char* what) {
  try {
    return std::regex(expr, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw usage_error(std::string(what) + " '" + expr + "' is not a valid regular expression: " + e.what());
  }
}
}  // namespace

TopicFilter::TopicFilter(const std::vector<std::string>& topics, const std::string& include,
                         const std::string& exclude)
    : topics_(topics.begin(), topics.end()), has_include_(!include.empty()), has_exclude_(!exclude.empty()) {
  if (has_include_) include_ = compile(include, "include expression");
  if (has_exclude_) exclude_ = compile(exclude, "exclude expression");
}

bool TopicFilter::selected(const std::string& topic) const {
  if (has_exclude_ && std::regex_match(topic, exclude_)) return false;
  if (topics_.empty() && !has_include_) return true;
  return topics_.count(topic) != 0 || (has_include_ && std::regex_match(topic, include_));
}

}  // namespace argus
