// Fixture: a base header that includes the convex folder (a backward include).
#pragma once
#include "core/convex/hull.h"
