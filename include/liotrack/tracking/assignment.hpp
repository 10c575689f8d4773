#pragma once
// Moved to liotrack/core/assignment.hpp (shared with the MOT metrics); kept until every
// includer is updated.
#include "liotrack/core/assignment.hpp"
