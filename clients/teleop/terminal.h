// The teleop's terminal: raw keyboard input and a full-screen status area, restored on
// every way out — normal return, exit(), std::terminate, SIGINT/SIGTERM/SIGHUP/SIGQUIT
// (which only set a flag; the loop then returns normally) and fatal signals (SIGSEGV,
// SIGABRT, SIGBUS, SIGFPE, SIGILL: restored from the handler, then re-raised).
// One instance per process; not thread-safe.
#pragma once

#include <string>
#include <vector>

namespace quadmpc::clients {

class Terminal {
 public:
  /// Puts stdin in raw mode (no echo, no line buffering, no signal keys) and switches
  /// stdout to the alternate screen with the cursor hidden. Throws std::runtime_error
  /// when stdin is not a terminal.
  Terminal();
  ~Terminal();  ///< Restores everything.
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  /// Waits up to timeout_ms for input; returns the keys read (bytes, or kKey* codes for
  /// arrows; a lone Esc is kKeyEscape).
  std::vector<int> ReadKeys(int timeout_ms);

  /// Redraws the screen with these lines (each cut to the terminal width).
  void Draw(const std::vector<std::string>& lines);

  /// True once SIGINT/SIGTERM/SIGHUP/SIGQUIT arrived.
  static bool StopRequested();
  /// The signal that requested the stop (0 if none).
  static int StopSignal();

  /// Restores the terminal now (idempotent; also called by the destructor).
  static void Restore();
};

}  // namespace quadmpc::clients
