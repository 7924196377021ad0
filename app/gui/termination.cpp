#include "termination.hpp"

#include <csignal>
#include <initializer_list>

namespace merge::gui {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_termination_signal(int sig) { g_signal = sig; }

}  // namespace

void install_termination_handlers() {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) std::signal(sig, on_termination_signal);
}

int termination_signal() { return g_signal; }

}  // namespace merge::gui
