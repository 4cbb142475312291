#pragma once
// Ctrl-C / SIGTERM: the handler only sets a flag; time loops poll it, stop at the next
// step boundary and close their output cleanly.
namespace fdem::core {

void install_interrupt_handler();
bool interrupted();
void clear_interrupt();

}  // namespace fdem::core
