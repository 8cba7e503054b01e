#pragma once
// The exit statuses of rimud, rimu-sim and rimuctl, by their <sysexits.h> names: the one
// place that says which ones the programs use. INTERFACES.md fixes the numbers, which the
// asserts below hold to; the programs return the names, never the numbers.
//
// It lives in daemon/ because an exit status is a program's word, and daemon/ is the first
// layer that holds programs (rimud's main, signals, sd_notify): core/ only computes, and
// drivers/ and config/ report failures to their caller (an exception, a callback), who
// decides how the process ends. tools/ may include every layer, so rimuctl and rimu-sim
// share it.
//
//   EX_OK           0  done
//   EXIT_FAILURE    1  the work itself failed: no reply, bad data, a failed plot (<cstdlib>)
//   EX_USAGE       64  bad command line: unknown flag, bad value, missing argument
//   EX_NOINPUT     66  an input file (stream, config, run, state) not found or unreadable
//   EX_UNAVAILABLE 69  rimud: the device stayed unavailable after device.retries
//   EX_OSERR       71  a pseudo-terminal, socket, signalfd or bound port cannot be set up
//   EX_CANTCREAT   73  an output file cannot be created
//   EX_IOERR       74  writing an output failed
//   EX_CONFIG      78  bad config (the message names the JSON pointer)
#include <sysexits.h>

#include <cstdlib>

static_assert(EX_OK == 0 && EXIT_FAILURE == 1);
static_assert(EX_USAGE == 64 && EX_NOINPUT == 66 && EX_UNAVAILABLE == 69 && EX_OSERR == 71);
static_assert(EX_CANTCREAT == 73 && EX_IOERR == 74 && EX_CONFIG == 78);
