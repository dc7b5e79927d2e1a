#include "render_counters.h"

namespace caustic {

RenderCounters& threadCounters()
{
    thread_local RenderCounters counters;
    return counters;
}

}  // namespace caustic
