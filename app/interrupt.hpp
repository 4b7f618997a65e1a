// SIGINT, SIGTERM and SIGHUP end a run cleanly: the handler only records the signal; the run
// loops poll interrupted() between steps, close the output with the state "interrupted" and exit
// with 128 + the signal number.
#pragma once

namespace sl {

void install_interrupt_handlers();
// The signal received since install_interrupt_handlers(), or 0.
int interrupted();

}  // namespace sl
