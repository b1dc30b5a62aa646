/* error.c -- error strings and the library version. */
#include "pysmooth.h"

const char *ps_strerror(int code)
{
    switch (code) {
    case PS_OK: return "success";
    case PS_EINVAL: return "an argument is out of its documented range";
    case PS_ENULL: return "a required pointer is NULL";
    case PS_EINDEX: return "a vertex index is negative or not less than the number of vertices";
    case PS_ENONFINITE: return "an input value is NaN or infinite";
    case PS_ECAPACITY: return "an output buffer is smaller than needed";
    case PS_ENOTTRI: return "the operation needs a mesh made of triangles only";
    case PS_EDEGENERATE: return "degenerate geometry: a zero-length edge or a row of weights summing to zero or less";
    case PS_ECANCELLED: return "cancelled by the progress callback";
    case PS_ENOMEM: return "out of memory";
    default: return "unknown error code";
    }
}

int ps_version(void)
{
    return PS_VERSION_MAJOR * 1000 + PS_VERSION_MINOR;
}
