#include "clients/teleop/terminal.h"

#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "clients/teleop/teleop_keys.h"

namespace quadmpc::clients {
namespace {

struct termios g_saved;
volatile sig_atomic_t g_raw = 0;          // 1 while the terminal is ours
volatile sig_atomic_t g_stop_signal = 0;  // the signal asking us to quit
std::atomic<bool> g_resized{false};
std::terminate_handler g_previous_terminate = nullptr;

constexpr char kEnter[] = "\x1b[?1049h\x1b[?25l\x1b[H\x1b[2J";
constexpr char kLeave[] = "\x1b[?25h\x1b[?1049l";

void WriteAll(const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(STDOUT_FILENO, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// Async-signal-safe: write() and tcsetattr() only.
void RestoreNow() {
  if (!g_raw) return;
  g_raw = 0;
  WriteAll(kLeave, sizeof(kLeave) - 1);
  tcsetattr(STDIN_FILENO, TCSAFLUSH, &g_saved);
}

void OnStopSignal(int sig) { g_stop_signal = sig; }
void OnResize(int) { g_resized.store(true); }

void OnFatalSignal(int sig) {
  RestoreNow();
  signal(sig, SIG_DFL);
  raise(sig);
}

void OnTerminate() {
  RestoreNow();
  if (g_previous_terminate != nullptr) g_previous_terminate();
  std::abort();
}

void Install(int sig, void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  sigaction(sig, &action, nullptr);
}

int TerminalWidth() {
  struct winsize ws {};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

}  // namespace

Terminal::Terminal() {
  if (!isatty(STDIN_FILENO)) throw std::runtime_error("stdin is not a terminal");
  if (!isatty(STDOUT_FILENO)) throw std::runtime_error("stdout is not a terminal");
  if (tcgetattr(STDIN_FILENO, &g_saved) != 0) {
    throw std::runtime_error(std::string("cannot read the terminal settings: ") +
                             std::strerror(errno));
  }
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) Install(sig, OnStopSignal);
  for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) Install(sig, OnFatalSignal);
  Install(SIGWINCH, OnResize);
  g_previous_terminate = std::set_terminate(OnTerminate);
  std::atexit(&Terminal::Restore);

  struct termios raw = g_saved;
  raw.c_lflag &= ~(ICANON | ECHO | ISIG | IEXTEN);
  raw.c_iflag &= ~(IXON | ICRNL | INLCR);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  if (tcsetattr(STDIN_FILENO, TCSAFLUSH, &raw) != 0) {
    throw std::runtime_error(std::string("cannot set the terminal to raw mode: ") +
                             std::strerror(errno));
  }
  g_raw = 1;
  WriteAll(kEnter, sizeof(kEnter) - 1);
}

Terminal::~Terminal() { Restore(); }

void Terminal::Restore() { RestoreNow(); }

bool Terminal::StopRequested() { return g_stop_signal != 0; }
int Terminal::StopSignal() { return g_stop_signal; }

std::vector<int> Terminal::ReadKeys(int timeout_ms) {
  std::vector<int> keys;
  struct pollfd fd = {STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, timeout_ms) <= 0) return keys;
  if (fd.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    keys.push_back(kKeyCtrlC);  // the terminal went away: quit
    return keys;
  }
  unsigned char buffer[64];
  ssize_t n = ::read(STDIN_FILENO, buffer, sizeof(buffer));
  if (n <= 0) return keys;
  // An Esc that starts an escape sequence may arrive alone; give the rest 30 ms.
  if (buffer[n - 1] == 27 && n < static_cast<ssize_t>(sizeof(buffer))) {
    struct pollfd more = {STDIN_FILENO, POLLIN, 0};
    if (poll(&more, 1, 30) > 0) {
      const ssize_t m = ::read(STDIN_FILENO, buffer + n, sizeof(buffer) - n);
      if (m > 0) n += m;
    }
  }
  for (ssize_t i = 0; i < n; ++i) {
    if (buffer[i] == 27 && i + 2 < n + 0 && (buffer[i + 1] == '[' || buffer[i + 1] == 'O')) {
      const unsigned char code = buffer[i + 2];
      i += 2;
      switch (code) {
        case 'A':
          keys.push_back(kKeyUp);
          break;
        case 'B':
          keys.push_back(kKeyDown);
          break;
        case 'C':
          keys.push_back(kKeyRight);
          break;
        case 'D':
          keys.push_back(kKeyLeft);
          break;
        default:
          // Skip the rest of an unknown CSI sequence (e.g. "\x1b[3~").
          while (i < n && !(buffer[i] >= 0x40 && buffer[i] <= 0x7e)) ++i;
          break;
      }
      continue;
    }
    keys.push_back(buffer[i]);
  }
  return keys;
}

void Terminal::Draw(const std::vector<std::string>& lines) {
  std::string out;
  if (g_resized.exchange(false)) out += "\x1b[2J";
  out += "\x1b[H";
  const std::size_t width = static_cast<std::size_t>(TerminalWidth());
  for (const std::string& line : lines) {
    out += line.size() > width ? line.substr(0, width) : line;
    out += "\x1b[K\r\n";
  }
  out += "\x1b[J";
  WriteAll(out.data(), out.size());
}

}  // namespace quadmpc::clients
