// Benchmarks run on one CPU: a machine's CPUs need not be equally fast (on this project's
// 2-vCPU machine one ran bakes 5–28 % slower than the other), and a process the scheduler
// moves between them mid-run measures a peer on one and brdfbake on the other. Linux only.
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#if defined(__linux__)
#include <sched.h>
#endif

namespace brdfbake::tools {

// Pins the calling process to `cpu`, or to the CPU it runs on when cpu < 0. Returns the CPU
// pinned to, or −1 when it could not (not Linux, or no such CPU).
inline int pin_to_cpu(int cpu) {
#if defined(__linux__)
  if (cpu < 0) cpu = sched_getcpu();
  if (cpu < 0 || cpu >= CPU_SETSIZE) return -1;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0 ? cpu : -1;
#else
  (void)cpu;
  return -1;
#endif
}

// The --cpu option of a benchmark, into *cpu (left at −1: the CPU it starts on).
inline void add_cpu_option(CLI::App& app, int* cpu) {
  app.add_option("--cpu", *cpu, "the CPU to run on (default: the one it starts on)")->check(CLI::Range(0, 4095));
}

// pin_to_cpu, failing loudly when the CPU asked for cannot be had (a default that cannot is
// only reported, by pinned_to).
inline int pin_as_asked(int cpu) {
  const int pinned = pin_to_cpu(cpu);
  if (cpu >= 0 && pinned < 0) throw std::runtime_error("cannot run on CPU " + std::to_string(cpu));
  return pinned;
}

// For a table's header: "pinned to CPU n", or that it is not.
inline std::string pinned_to(int cpu) { return cpu >= 0 ? "pinned to CPU " + std::to_string(cpu) : "not pinned to a CPU"; }

}  // namespace brdfbake::tools
