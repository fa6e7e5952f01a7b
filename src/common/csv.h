#pragma once
/// @file The CSV field rules every reader shares (eval's ground truth, tracks, detections and
/// labels; analytics' tracks): fields split at commas, each trimmed of spaces, tabs and line
/// ends, and one pair of enclosing double quotes removed. Readers keep their own policies
/// (strict errors or counted skips) on top.

#include <optional>
#include <string>
#include <vector>

namespace laflector::csv {

/// The fields of one line ("a, b,\"c\"" -> {"a", "b", "c"}; "" -> {""}).
std::vector<std::string> splitLine(const std::string& line);
/// The field trimmed of ' ', '\t', '\r', '\n' and of one pair of enclosing '"'.
std::string trimField(const std::string& field);
/// A blank line or one whose first non-blank character is '#'.
bool isBlankOrComment(const std::string& line);
/// The whole field as a number (strtod: NaN and inf are numbers too); nullopt when it is empty
/// or has anything else.
std::optional<double> parseNumber(const std::string& field);

}  // namespace laflector::csv
