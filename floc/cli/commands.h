#pragma once
// Each subcommand registers its flags on the app and returns the function that runs it.
#include <CLI/CLI.hpp>
#include <functional>

namespace floc::cli {

using Runner = std::function<int()>;
Runner AddDesdfCommand(CLI::App& app);
Runner AddEvalOracleCommand(CLI::App& app);
Runner AddTrackOracleCommand(CLI::App& app);
Runner AddInfoCommand(CLI::App& app);
Runner AddBenchCoreCommand(CLI::App& app);
Runner AddBuiltinDataCommand(CLI::App& app);
Runner AddSynthCommand(CLI::App& app);
Runner AddTablesCommand(CLI::App& app);
Runner AddPlanCommand(CLI::App& app);
Runner AddConfigHashCommand(CLI::App& app);
Runner AddMachineCommand(CLI::App& app);
Runner AddFigureHistoryCommand(CLI::App& app);
Runner AddFigureCompareCommand(CLI::App& app);
Runner AddFigureCurvesCommand(CLI::App& app);
Runner AddFigureBandsCommand(CLI::App& app);

// The commands that need LibTorch, defined in floc-torch's sources only. Weak: in the floc
// executable, which does not link them, their addresses are null, and floc hands those
// commands to floc-torch (main.cpp).
[[gnu::weak]] Runner AddTrainCommand(CLI::App& app);
[[gnu::weak]] Runner AddEvalCommand(CLI::App& app);
[[gnu::weak]] Runner AddTrackCommand(CLI::App& app);
[[gnu::weak]] Runner AddRoomClassifierCommand(CLI::App& app);
[[gnu::weak]] Runner AddBenchModelsCommand(CLI::App& app);
[[gnu::weak]] Runner AddPretrainCommand(CLI::App& app);
[[gnu::weak]] Runner AddBenchClusterCommand(CLI::App& app);
[[gnu::weak]] Runner AddPfNetTrainCommand(CLI::App& app);
[[gnu::weak]] Runner AddPfNetEvalCommand(CLI::App& app);
[[gnu::weak]] Runner AddLaserTrainCommand(CLI::App& app);
[[gnu::weak]] Runner AddLaserEvalCommand(CLI::App& app);
[[gnu::weak]] Runner AddLaserTrackCommand(CLI::App& app);

}  // namespace floc::cli
