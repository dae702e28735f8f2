/* IMU frame builder. */
#include "hoov/framer.h"

#include <string.h>

static uint8_t clamp_spf(uint8_t spf)
{
	if (spf < 1u) {
		return 1u;
	}
	return spf > HOOV_IMU_MAX_SAMPLES ? (uint8_t)HOOV_IMU_MAX_SAMPLES : spf;
}

void hoov_framer_init(hoov_framer_t *f, uint8_t samples_per_frame, uint32_t period_ns)
{
	memset(f, 0, sizeof(*f));
	f->spf = clamp_spf(samples_per_frame);
	f->period_ns = period_ns;
	f->pending_flags = HOOV_IMU_FLAG_STREAM_START;
}

void hoov_framer_set_spf(hoov_framer_t *f, uint8_t samples_per_frame)
{
	f->spf = clamp_spf(samples_per_frame);
}

static void emit(hoov_framer_t *f, hoov_imu_batch_t *out)
{
	f->cur.seq = f->seq++;
	f->cur.period_ns = f->period_ns;
	*out = f->cur;
	f->cur.n = 0;
	f->cur.flags = 0;
}

bool hoov_framer_skip(hoov_framer_t *f, uint32_t n, uint8_t flag, hoov_imu_batch_t *out)
{
	bool emitted = false;
	if (n == 0u) {
		return false;
	}
	if (f->cur.n > 0u) {
		emit(f, out);
		emitted = true;
	}
	f->next_index += n;
	f->pending_flags |= flag;
	return emitted;
}

bool hoov_framer_flush(hoov_framer_t *f, hoov_imu_batch_t *out)
{
	if (f->cur.n == 0u) {
		return false;
	}
	emit(f, out);
	return true;
}

bool hoov_framer_push(hoov_framer_t *f, const hoov_sample_t *s, hoov_imu_batch_t *out)
{
	hoov_imu_batch_t *b = &f->cur;

	if (b->n == 0u) {
		b->first_sample_index = f->next_index;
		b->t0 = s->t;
		b->flags = f->pending_flags;
		f->pending_flags = 0;
	}
	uint8_t flags = s->flags & (HOOV_IMU_FLAG_HAPTIC_ACTIVE | HOOV_IMU_FLAG_FIFO_OVERRUN);
	for (unsigned a = 0; a < 3u; a++) {
		b->samples[b->n][a] = s->acc[a];
		b->samples[b->n][3u + a] = s->gyro[a];
		if (s->acc[a] == INT16_MIN || s->acc[a] == INT16_MAX || s->gyro[a] == INT16_MIN ||
		    s->gyro[a] == INT16_MAX) {
			flags |= HOOV_IMU_FLAG_CLIPPED;
		}
	}
	b->flags |= flags;
	b->n++;
	f->next_index++;
	if (b->n >= f->spf) {
		emit(f, out);
		return true;
	}
	return false;
}
