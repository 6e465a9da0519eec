// `imgtool pipeline` (apps/cmd_pipeline.cpp), registered in main.cpp's subcommand table.
#pragma once

#include "apps/cli.hpp"

namespace imgtool::cli {

Subcommand pipeline_command();

}  // namespace imgtool::cli
