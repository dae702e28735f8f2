/* IMU frame builder: batches timestamped samples into IMU_BATCH messages with a frame sequence
 * number, the index of the first sample, the device time of the first sample and flags. */
#ifndef HOOV_FRAMER_H
#define HOOV_FRAMER_H

#include <stdbool.h>
#include <stdint.h>

#include "hoov/protocol.h"

typedef struct {
	int16_t acc[3];  /* raw LSB, chip axes */
	int16_t gyro[3]; /* raw LSB, chip axes */
	uint32_t t;      /* device time of the sample, ticks */
	uint16_t gap_before; /* samples lost just before this one (ring overflow), saturating */
	uint8_t flags;   /* per-sample HOOV_IMU_FLAG_* (HAPTIC_ACTIVE, FIFO_OVERRUN) */
} hoov_sample_t;

typedef struct {
	hoov_imu_batch_t cur;  /* batch being filled (private) */
	uint32_t next_index;   /* index of the next sample pushed */
	uint32_t period_ns;    /* sample period written into each batch, ns */
	uint16_t seq;          /* seq of the next batch */
	uint8_t spf;           /* samples per frame, 1..8 */
	uint8_t pending_flags; /* flags for the next batch (overrun, ring overflow, stream start) */
} hoov_framer_t;

/* Start a stream: index 0, seq 0, the first batch carries STREAM_START. spf is clamped to 1..8. */
void hoov_framer_init(hoov_framer_t *f, uint8_t samples_per_frame, uint32_t period_ns);

/* Change the batch size; takes effect from the next batch (a partial batch is kept). */
void hoov_framer_set_spf(hoov_framer_t *f, uint8_t samples_per_frame);

/* Samples were lost before the next one: advance the index by `n` and flag the next batch. A partial
 * batch is closed first (indices in a batch are consecutive): returns true if one went to *out. */
bool hoov_framer_skip(hoov_framer_t *f, uint32_t n, uint8_t flag, hoov_imu_batch_t *out);

/* Add a sample. Returns true when a batch is complete and copied to *out. */
bool hoov_framer_push(hoov_framer_t *f, const hoov_sample_t *s, hoov_imu_batch_t *out);

/* Emit a partial batch (e.g. before a configuration change). Returns true if one was emitted. */
bool hoov_framer_flush(hoov_framer_t *f, hoov_imu_batch_t *out);

#endif
