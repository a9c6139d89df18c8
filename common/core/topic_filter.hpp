#pragma once
// Which topics a tool takes (recorder, replay): an explicit list, an include expression, an exclude
// expression. Pure.

#include <regex>
#include <set>
#include <string>
#include <vector>

namespace argus {

class TopicFilter {
 public:
  /// Empty `topics` and empty `include` = every topic. `exclude` always wins. Throws a
  /// usage error naming the expression when it is not a valid regular expression.
  TopicFilter(const std::vector<std::string>& topics, const std::string& include,
              const std::string& exclude);
  [[nodiscard]] bool selected(const std::string& topic) const;

 private:
  std::set<std::string> topics_;
  bool has_include_ = false, has_exclude_ = false;
  std::regex include_, exclude_;
};

}  // namespace argus
