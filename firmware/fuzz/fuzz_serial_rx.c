/* libFuzzer target: the serial receiver (COBS + CRC + message decode) on arbitrary byte streams.
 * Invariants: no crash / UB / out-of-bounds (ASan, UBSan); every decoded message re-encodes to a
 * payload that decodes to the same message; raw payload decode never accepts an invalid length. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hoov/cobs.h"
#include "hoov/protocol.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static hoov_serial_rx_t rx;
	uint8_t buf[HOOV_MAX_FRAME];
	hoov_msg_t m, m2;

	hoov_serial_rx_init(&rx);
	for (size_t i = 0; i < size; i++) {
		if (hoov_serial_rx_push_msg(&rx, data[i], &m) == 1) {
			const int n = hoov_msg_encode(&m, buf, sizeof(buf));
			if (n <= 0 || hoov_msg_decode(buf, (size_t)n, &m2) != HOOV_OK || memcmp(&m, &m2, sizeof(m)) != 0) {
				abort();
			}
			if (hoov_msg_frame_serial(&m, buf, sizeof(buf)) <= 0) {
				abort();
			}
		}
	}
	if (rx.stats.bytes_in != size) {
		abort();
	}
	/* the same bytes as one payload and as one COBS block */
	if (hoov_msg_decode(data, size, &m) == HOOV_OK) {
		const int n = hoov_msg_encode(&m, buf, sizeof(buf));
		if (n != (int)size || memcmp(buf, data, size) != 0) {
			abort(); /* an accepted payload must be canonical */
		}
	}
	size_t out = 0;
	if (hoov_cobs_decode(data, size, buf, sizeof(buf), &out) == HOOV_OK && out > sizeof(buf)) {
		abort();
	}
	return 0;
}
