#pragma once
// Termination by a signal (SIGTERM: a logout, `kill`; SIGINT: Ctrl+C in the terminal; SIGHUP:
// the terminal closed). The editor ends at its next frame, as if it had crashed but with its
// unsaved work autosaved just then: the next start offers to recover it (exit_keeping_work).

namespace merge::gui {

/// Installs the handlers; the frame loops then ask termination_signal() every frame.
void install_termination_handlers();

/// The signal received, 0 if none.
int termination_signal();

}  // namespace merge::gui
