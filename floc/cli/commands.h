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
Runner AddTrainCommand(CLI::App& app);
Runner AddEvalCommand(CLI::App& app);
Runner AddTrackCommand(CLI::App& app);
Runner AddRoomClassifierCommand(CLI::App& app);
Runner AddBenchModelsCommand(CLI::App& app);
Runner AddPretrainCommand(CLI::App& app);
Runner AddBenchClusterCommand(CLI::App& app);
Runner AddTablesCommand(CLI::App& app);
Runner AddPlanCommand(CLI::App& app);
Runner AddConfigHashCommand(CLI::App& app);
Runner AddMachineCommand(CLI::App& app);
Runner AddFigureHistoryCommand(CLI::App& app);
Runner AddFigureCompareCommand(CLI::App& app);
Runner AddFigureCurvesCommand(CLI::App& app);
Runner AddFigureBandsCommand(CLI::App& app);
Runner AddPfNetTrainCommand(CLI::App& app);
Runner AddPfNetEvalCommand(CLI::App& app);
Runner AddLaserTrainCommand(CLI::App& app);
Runner AddLaserEvalCommand(CLI::App& app);
Runner AddLaserTrackCommand(CLI::App& app);

}  // namespace floc::cli
