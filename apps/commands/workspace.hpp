#pragma once
// Shared by the stage commands: which workspace file a stage reads when the user names none.

#include "headway/pipeline/workspace.hpp"

namespace headway::apps {

using pipeline::DefaultPosesFile;

}  // namespace headway::apps
