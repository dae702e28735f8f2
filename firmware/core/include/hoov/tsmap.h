/* Maps LSM6DSOX timestamp ticks to device time (us) from occasional (imu_ticks, device_us) pairs.
 * A pair read over SPI is late by the read latency, never early, so the map follows the earliest
 * observations at once and later ones slowly (clock drift of the trimmed IMU clock vs the MCU). */
#ifndef HOOV_TSMAP_H
#define HOOV_TSMAP_H

#include <stdbool.h>
#include <stdint.h>

#define HOOV_TSMAP_MAX_LATE_US 5000u /* a pair later than this is not read latency: re-anchor */

typedef struct {
	uint32_t tick_ps;    /* one IMU timestamp tick, ps (25 us / (1 + 0.0015 freq_fine)) */
	uint32_t anchor_imu; /* IMU ticks */
	uint32_t anchor_dev; /* device time, us */
	bool valid;
	uint8_t creep_shift; /* late observations move the map by err >> creep_shift */
} hoov_tsmap_t;

/* 25 us nominal tick trimmed by FREQ_FINE (0.15 % per LSB), in ps. */
uint32_t hoov_tsmap_tick_ps(int8_t freq_fine);
void hoov_tsmap_init(hoov_tsmap_t *m, int8_t freq_fine);
/* Record that the IMU counter read `imu` at (or shortly before) device time `dev_us`. */
void hoov_tsmap_observe(hoov_tsmap_t *m, uint32_t imu, uint32_t dev_us);
/* Device time (us) of an IMU timestamp; valid within +-2^31 ticks of the anchor. */
uint32_t hoov_tsmap_map(const hoov_tsmap_t *m, uint32_t imu);

#endif
