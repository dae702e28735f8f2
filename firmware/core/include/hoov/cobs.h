/* Consistent Overhead Byte Stuffing (Cheshire & Baker 1999), canonical form. No delimiter handling. */
#ifndef HOOV_COBS_H
#define HOOV_COBS_H

#include <stddef.h>
#include <stdint.h>

/* Worst-case encoded size of n input bytes (bytes). */
#define HOOV_COBS_MAX_ENCODED(n) ((n) + (n) / 254u + 1u)

/* Encode `len` bytes into `out` (capacity `cap` bytes). Returns the encoded length (>= 1), or 0 if
 * `out` is too small. The output contains no 0x00 byte. */
size_t hoov_cobs_encode(const uint8_t *in, size_t len, uint8_t *out, size_t cap);

/* Decode `len` encoded bytes (no delimiter) into `out`. Returns 0 and sets *out_len, or
 * HOOV_ERR_COBS (a zero byte, or a code byte past the end), HOOV_ERR_NOSPACE. In-place is not allowed. */
int hoov_cobs_decode(const uint8_t *in, size_t len, uint8_t *out, size_t cap, size_t *out_len);

#endif
