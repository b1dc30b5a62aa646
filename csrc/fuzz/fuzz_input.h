/* fuzz_input.h -- reads typed values from a libFuzzer input; past the end
 * every read gives 0, so any input is a valid (if short) description.
 * FUZZ_ASSERT aborts, which libFuzzer reports as a crash with the input. */
#ifndef PS_FUZZ_INPUT_H
#define PS_FUZZ_INPUT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct fuzz_input {
    const uint8_t *data;
    size_t size, pos;
} fuzz_input;

#define FUZZ_ASSERT(cond)                                                        \
    do {                                                                         \
        if (!(cond)) {                                                           \
            fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, \
                    #cond);                                                      \
            abort();                                                             \
        }                                                                        \
    } while (0)

static inline uint8_t take_u8(fuzz_input *in)
{
    return in->pos < in->size ? in->data[in->pos++] : 0;
}

static inline uint32_t take_u32(fuzz_input *in)
{
    uint32_t v = 0;
    for (int k = 0; k < 4; k++)
        v = (v << 8) | take_u8(in);
    return v;
}

/* A number in [0, bound) (bound >= 1). */
static inline int64_t take_below(fuzz_input *in, int64_t bound)
{
    uint32_t v = bound <= 256 ? take_u8(in) : take_u32(in);
    return (int64_t)(v % (uint32_t)bound);
}

/* Any bit pattern: NaNs, infinities, subnormals, huge values. */
static inline double take_raw_double(fuzz_input *in)
{
    uint64_t bits = 0;
    for (int k = 0; k < 8; k++)
        bits = (bits << 8) | take_u8(in);
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* A "mostly reasonable" double: small integers and fractions, with the
 * occasional special value or raw pattern. */
static inline double take_double(fuzz_input *in)
{
    static const double special[] = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300,
                                     1e300, -1e300, 4.9e-324, 1.7976931348623157e308};
    uint8_t tag = take_u8(in);
    if (tag < 200)
        return ((double)(int8_t)take_u8(in)) / 16.0;
    if (tag < 230)
        return special[tag % (sizeof special / sizeof special[0])];
    if (tag < 240)
        return tag % 2 ? NAN : (tag % 4 == 0 ? INFINITY : -INFINITY);
    return take_raw_double(in);
}

#endif
