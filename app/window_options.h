// The options every windowed program (editor, viewer) shares: window size and the headless mode
// (--frames N --screenshot OUT.png) that the GUI tests run under xvfb-run.
#pragma once

#include <vector>

#include "command_line.h"
#include "standee/render/run_options.h"

namespace standee::app {

std::vector<OptionSpec> windowOptionSpecs();
/// Reads --size, --frames and --screenshot; false after a message on a bad value.
bool readWindowOptions(const CommandLine& line, render::RunOptions& options, int minWidth = 16, int minHeight = 16);

}  // namespace standee::app
