/**
 * @file status.h
 * @brief Status codes shared by every AMIGO C core (SUNDIALS-style).
 *
 * 0 is success, > 0 is information (the call did its work and reports an event), < 0 is failure
 * (outputs are left untouched). amigo_status_str() turns a code into words.
 */
#ifndef AMIGO_DYNAMICS_STATUS_H
#define AMIGO_DYNAMICS_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/** Return code of every fallible AMIGO core function. */
typedef enum amigo_status {
    AMIGO_OK = 0,                 /**< success */
    AMIGO_INFO_SATURATED = 1,     /**< success; an actuator or limit saturated */
    AMIGO_INFO_EVENT = 2,         /**< success; an event (root) was located and the step stopped there */
    AMIGO_INFO_CONTACT = 3,       /**< success; the body is in contact */
    AMIGO_INFO_CLAMPED = 4,       /**< success; an input was clamped to its valid range */
    AMIGO_INFO_FLIPPED = 5,       /**< success; inward mesh winding was flipped as requested */
    AMIGO_ERR_NULL = -1,          /**< a required pointer was NULL */
    AMIGO_ERR_NONFINITE = -2,     /**< an input was NaN or infinite */
    AMIGO_ERR_PARAM = -3,         /**< parameters failed validation */
    AMIGO_ERR_RANGE = -4,         /**< an input was outside its valid range */
    AMIGO_ERR_NOMEM = -5,         /**< allocation failed (only in _create/_init) */
    AMIGO_ERR_IO = -6,            /**< a file could not be opened or read */
    AMIGO_ERR_PARSE = -7,         /**< a file was malformed */
    AMIGO_ERR_MESH = -8,          /**< a mesh failed topological or geometric validation */
    AMIGO_ERR_CAPACITY = -9,      /**< a fixed-capacity buffer was too small */
    AMIGO_ERR_CONVERGENCE = -10,  /**< an iteration did not converge */
    AMIGO_ERR_INTEGRATOR = -11,   /**< the ODE integrator failed */
    AMIGO_ERR_ESCAPE = -12,       /**< the trajectory would escape the body */
    AMIGO_ERR_TERRAIN = -13,      /**< the trajectory intersects the terrain */
    AMIGO_ERR_UNREACHABLE = -14,  /**< the target cannot be reached under the constraints */
    AMIGO_ERR_STATE = -15,        /**< the call is not valid in the current state */
    AMIGO_ERR_UNSUPPORTED = -16,  /**< the requested feature or format is not supported */
    AMIGO_ERR_INTERNAL = -17      /**< an internal invariant failed (a bug) */
} amigo_status;

/** @return a static English description of @p s (never NULL). */
const char *amigo_status_str(amigo_status s);

/** Size of an amigo_errbuf message. */
#define AMIGO_ERRBUF_LEN 512

/** Caller-owned buffer for a human-readable error detail (file, line, problem). */
typedef struct amigo_errbuf {
    char msg[AMIGO_ERRBUF_LEN]; /**< NUL-terminated message, empty when none */
} amigo_errbuf;

/**
 * printf-style write into @p eb (NULL-safe: does nothing when @p eb is NULL).
 * @return @p s, so that a caller can write `return amigo_errbuf_set(eb, AMIGO_ERR_PARSE, "...")`.
 */
amigo_status amigo_errbuf_set(amigo_errbuf *eb, amigo_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_STATUS_H */
