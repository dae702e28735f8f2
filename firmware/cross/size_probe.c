/* Size probe: an image that calls the whole core (as the Zephyr app does), linked with newlib-nano,
 * to measure the core's flash including what it pulls from libc/libm (sinf, cosf, powf, lrintf,
 * memcpy...). Built twice: with HOOV_SIZE_PROBE_CORE and without (the baseline). Never run. */
#include <stdint.h>

#ifdef HOOV_SIZE_PROBE_CORE
#include "hoov/band.h"

static int rd(void *h, uint8_t reg, uint8_t *buf, size_t len)
{
	(void)h;
	for (size_t i = 0; i < len; i++) {
		buf[i] = reg;
	}
	return 0;
}

static int wr(void *h, uint8_t reg, const uint8_t *buf, size_t len)
{
	(void)h;
	(void)reg;
	(void)buf;
	(void)len;
	return 0;
}

static hoov_band_t band;
static hoov_sample_t ring[512];
static hoov_serial_rx_t rx;
volatile uint8_t sink;
#endif

int main(void)
{
#ifdef HOOV_SIZE_PROBE_CORE
	const hoov_bus_t bus = {rd, wr, NULL, NULL};
	const hoov_band_info_t info = {0, 1, 0, 1, HOOV_LINK_FLAG_BLE, 2000, NULL};
	hoov_msg_t m, rep[2];
	uint8_t frame[HOOV_MAX_FRAME];
	int16_t pcm[8];
	(void)hoov_band_init(&band, &bus, ring, 512, &info, 0);
	(void)hoov_band_start_imu(&band);
	(void)hoov_band_imu_service(&band, 1);
	while (hoov_band_next_frame(&band, 8, &m) == 1) {
		(void)hoov_msg_frame_serial(&m, frame, sizeof(frame));
	}
	hoov_band_status(&band, 2, &m);
	hoov_band_hello(&band, &m);
	(void)hoov_band_command(&band, frame, sink, 3, rep, 2);
	(void)hoov_band_render_audio(&band, 4, pcm, 8);
	(void)hoov_band_amp_poll(&band, 5);
	hoov_serial_rx_init(&rx);
	(void)hoov_serial_rx_push_msg(&rx, sink, &m);
	sink = (uint8_t)(frame[0] + pcm[1]);
#endif
	return 0;
}
