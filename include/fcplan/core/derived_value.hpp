// One value the library filled in for the user, and why (report.json "derived_parameters").
#pragma once

#include <string>

namespace fcplan {

struct DerivedValue {
  std::string key;     // "section.field"
  std::string value;   // as set, in the input frame
  std::string reason;
  std::string text() const { return key + " = " + value + " (" + reason + ")"; }
};

}  // namespace fcplan
