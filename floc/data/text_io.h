#pragma once
// Strict readers for the dataset's text files; every error names the file and the line.
#include <string>
#include <vector>

#include "floc/geometry/pose.h"

namespace floc::data {

// Whitespace-separated numbers of one line; throws "<file>:<line>: ..." for a non-number or
// a non-finite value.
std::vector<double> ParseNumbers(const std::string& line, const std::string& file, int line_no);
// Non-empty lines of a text file (a trailing blank line is not a record).
std::vector<std::string> ReadLines(const std::string& path);

// poses.txt: one "x y yaw" per image (metres, radians). Extra columns are an error.
std::vector<geometry::Pose2> LoadPoses(const std::string& path);
// depthN.txt: `columns` values per line (lines may end with a space).
std::vector<std::vector<float>> LoadDepths(const std::string& path, int columns);
// The pose as SavePoses writes it and LoadPoses reads it back (6 decimals): writers compute
// depths and images from this, so that files agree with the poses a reader sees.
geometry::Pose2 QuantizePose(const geometry::Pose2& pose);
// Writers matching the reader (atomic).
void SavePoses(const std::string& path, const std::vector<geometry::Pose2>& poses);
void SaveDepths(const std::string& path, const std::vector<std::vector<float>>& depths);

}  // namespace floc::data
