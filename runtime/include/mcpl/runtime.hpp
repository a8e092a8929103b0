#pragma once
// The whole public runtime API.
#include "mcpl/runtime/analysis.hpp"
#include "mcpl/runtime/balance.hpp"
#include "mcpl/runtime/channel.hpp"
#include "mcpl/runtime/errors.hpp"
#include "mcpl/runtime/executor.hpp"
#include "mcpl/runtime/fifo_sizing.hpp"
#include "mcpl/runtime/graph.hpp"
#include "mcpl/runtime/process.hpp"
#include "mcpl/runtime/profile.hpp"
#include "mcpl/runtime/replicate.hpp"
#include "mcpl/runtime/rng.hpp"
#include "mcpl/runtime/task.hpp"
