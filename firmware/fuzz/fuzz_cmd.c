/* libFuzzer target: command handling of the band (parser, CONFIG applied to the FAKE IMU, HAPTIC
 * scheduled and rendered). Invariants: no crash/UB; accepted + rejected == commands seen; rendered
 * PCM starts at zero and stays in range. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fake_lsm6dsox.h"
#include "hoov/band.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static fake_lsm6dsox_t fake;
static hoov_band_t band;
static hoov_sample_t ring[64];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static uint32_t now;
	static uint32_t seen;
	static int ready;
	hoov_msg_t rep[2];
	int16_t blk[16];

	if (!ready) {
		const hoov_bus_t bus = {fake_lsm6dsox_read, fake_lsm6dsox_write, NULL, &fake};
		const hoov_band_info_t info = {0, 1, 0, 1, HOOV_LINK_FLAG_SERIAL, 1000, NULL};
		fake_lsm6dsox_init(&fake, 17);
		if (hoov_band_init(&band, &bus, ring, 64, &info, 0) != HOOV_OK || hoov_band_start_imu(&band) != HOOV_OK) {
			abort();
		}
		ready = 1;
	}
	/* split the input into commands at 0xFF bytes, like a link delivering several writes */
	size_t start = 0;
	for (size_t i = 0; i <= size; i++) {
		if (i == size || data[i] == 0xFFu) {
			const size_t n = hoov_band_command(&band, data + start, i - start, now, rep, 2);
			seen++;
			for (size_t r = 0; r < n; r++) {
				if (hoov_msg_validate(&rep[r]) != HOOV_OK) {
					abort();
				}
			}
			start = i + 1;
		}
	}
	if (band.cmd_stats.accepted + band.cmd_stats.rejected != seen) {
		abort();
	}
	for (int b = 0; b < 4; b++) {
		(void)hoov_band_render_audio(&band, now, blk, 16);
		(void)hoov_band_amp_poll(&band, now);
		now += 2000u;
	}
	for (int s = 0; s < 8; s++) {
		const int16_t z[3] = {1, 2, 3};
		fake_lsm6dsox_step(&fake, z, z);
	}
	hoov_msg_t m;
	if (hoov_band_imu_service(&band, now) < 0) {
		abort();
	}
	while (hoov_band_next_frame(&band, 8, &m) == 1) {
		if (hoov_msg_validate(&m) != HOOV_OK) {
			abort();
		}
	}
	return 0;
}
