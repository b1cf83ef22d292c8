#pragma once
// Readers throw core::DataError (headway/core/error.hpp), named here as io::DataError too.

#include "headway/core/error.hpp"

namespace headway::io {

using core::DataError;

}  // namespace headway::io
