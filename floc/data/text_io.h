#pragma once
// Strict readers for the dataset's text files; every error names the file and the line.
#include <string>
#include <utility>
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

// A comma-separated file (no quoting): the header and the data lines (comments '#' and blank
// lines skipped) with their line numbers; a line with another field count than the header is an
// error naming it.
struct CsvRows {
  std::vector<std::string> header;
  std::vector<std::pair<int, std::vector<std::string>>> rows;
};
std::vector<std::string> SplitCsv(const std::string& line);
CsvRows ReadCsv(const std::string& path);
// The index of a header column: -1 (Optional) or an error naming the file when there is none.
int OptionalCsvColumn(const CsvRows& csv, const std::string& name);
int CsvColumn(const CsvRows& csv, const std::string& name, const std::string& path);
// A whole field as an integer / a finite number, or an error "<where>: '<s>' is not ...".
int ParseIntField(const std::string& s, const std::string& where);
double ParseFiniteField(const std::string& s, const std::string& where);

}  // namespace floc::data
