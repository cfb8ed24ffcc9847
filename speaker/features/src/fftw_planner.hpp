#pragma once
// FFTW's planner is not thread-safe (its execution is): every plan of the features part is made
// and destroyed under this one lock.
#include <mutex>

namespace sigtrack::speaker {

std::mutex& fftw_planner_mutex();

}  // namespace sigtrack::speaker
