// Fixture: a convex header that includes base (allowed).
#pragma once
#include "core/base/math.h"
