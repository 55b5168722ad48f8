#pragma once
// Logging goes through spdlog; libraries log at debug level only, callers decide what to show.
#include <spdlog/spdlog.h>
