/* Status codes of the AMIGO cores. */
#include "amigo_dynamics/status.h"

#include <stdarg.h>
#include <stdio.h>

const char *amigo_status_str(amigo_status s)
{
    switch (s) {
    case AMIGO_OK: return "ok";
    case AMIGO_INFO_SATURATED: return "ok, saturated";
    case AMIGO_INFO_EVENT: return "ok, event located";
    case AMIGO_INFO_CONTACT: return "ok, in contact";
    case AMIGO_INFO_CLAMPED: return "ok, input clamped";
    case AMIGO_INFO_FLIPPED: return "ok, mesh winding flipped";
    case AMIGO_ERR_NULL: return "NULL pointer argument";
    case AMIGO_ERR_NONFINITE: return "non-finite (NaN or Inf) input";
    case AMIGO_ERR_PARAM: return "invalid parameters";
    case AMIGO_ERR_RANGE: return "input out of range";
    case AMIGO_ERR_NOMEM: return "out of memory";
    case AMIGO_ERR_IO: return "I/O error";
    case AMIGO_ERR_PARSE: return "malformed input file";
    case AMIGO_ERR_MESH: return "invalid mesh";
    case AMIGO_ERR_CAPACITY: return "capacity exceeded";
    case AMIGO_ERR_CONVERGENCE: return "no convergence";
    case AMIGO_ERR_INTEGRATOR: return "integrator failure";
    case AMIGO_ERR_ESCAPE: return "trajectory would escape";
    case AMIGO_ERR_TERRAIN: return "trajectory hits terrain";
    case AMIGO_ERR_UNREACHABLE: return "target unreachable";
    case AMIGO_ERR_STATE: return "invalid call in current state";
    case AMIGO_ERR_UNSUPPORTED: return "unsupported";
    case AMIGO_ERR_INTERNAL: return "internal error";
    }
    return "unknown status";
}

amigo_status amigo_errbuf_set(amigo_errbuf *eb, amigo_status s, const char *fmt, ...)
{
    if (eb != NULL && fmt != NULL) {
        va_list ap;
        va_start(ap, fmt);
        (void)vsnprintf(eb->msg, sizeof eb->msg, fmt, ap);
        va_end(ap);
    }
    return s;
}
