#pragma once
// Everything of Slate, the behavior architecture of thesis §5.2 (docs/slate.md).
#include "domo/slate/arbitrator.hpp"
#include "domo/slate/common.hpp"
#include "domo/slate/fsa.hpp"
#include "domo/slate/local_transport.hpp"
#include "domo/slate/module.hpp"
#include "domo/slate/monostable.hpp"
#include "domo/slate/port.hpp"
#include "domo/slate/process.hpp"
#include "domo/slate/scheduler.hpp"
#include "domo/slate/thread.hpp"
#include "domo/slate/trace.hpp"
#include "domo/slate/wire.hpp"
