/* COBS encode/decode, canonical form (no trailing code byte after a final full 254-byte block). */
#include "hoov/cobs.h"

#include "hoov/error.h"

size_t hoov_cobs_encode(const uint8_t *in, size_t len, uint8_t *out, size_t cap)
{
	size_t code_pos = 0; /* where the current block's code byte goes */
	size_t o = 1;        /* next output byte */
	uint8_t code = 1;    /* 1 + bytes in the current block */

	if (cap < 1u) {
		return 0;
	}
	for (size_t i = 0; i < len; i++) {
		if (in[i] == 0u) {
			out[code_pos] = code;
			code_pos = o;
			code = 1;
			if (o >= cap) {
				return 0;
			}
			o++;
		} else {
			if (o >= cap) {
				return 0;
			}
			out[o++] = in[i];
			code++;
			if (code == 0xFFu) {
				out[code_pos] = code;
				code = 1;
				if (i + 1u == len) {
					return o; /* the input ended on a full block */
				}
				code_pos = o;
				if (o >= cap) {
					return 0;
				}
				o++;
			}
		}
	}
	out[code_pos] = code;
	return o;
}

int hoov_cobs_decode(const uint8_t *in, size_t len, uint8_t *out, size_t cap, size_t *out_len)
{
	size_t i = 0;
	size_t o = 0;

	if (len == 0u) {
		return HOOV_ERR_COBS;
	}
	while (i < len) {
		const uint8_t code = in[i];
		if (code == 0u || (size_t)code > len - i) {
			return HOOV_ERR_COBS;
		}
		for (size_t k = 1; k < code; k++) {
			if (in[i + k] == 0u) {
				return HOOV_ERR_COBS;
			}
			if (o >= cap) {
				return HOOV_ERR_NOSPACE;
			}
			out[o++] = in[i + k];
		}
		i += code;
		if (code != 0xFFu && i < len) {
			if (o >= cap) {
				return HOOV_ERR_NOSPACE;
			}
			out[o++] = 0u;
		}
	}
	*out_len = o;
	return HOOV_OK;
}
