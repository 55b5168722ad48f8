#pragma once
// Test helpers: scratch folders and the location of the reference fixtures.
#include <string>

namespace floc::testing {

// A fresh empty folder under the system temp dir, unique per call.
std::string TempDir(const std::string& tag);
// Folder holding f3loc/*.pt: $FLOC_GOLDEN_DIR, else the repository's tests/golden; throws when it
// is missing, so parity tests fail loudly instead of skipping.
std::string GoldenDir();
// Number of entries (files and folders) below a folder; 0 when it does not exist.
int CountEntries(const std::string& dir);

}  // namespace floc::testing
