// Must not compile in monovbi_solvers' include context: no tyre, beam or curve in solvers/.
#include "model/bridge/bridge.hpp"
