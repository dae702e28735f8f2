/* IMU timestamp -> device time map. */
#include "hoov/tsmap.h"

uint32_t hoov_tsmap_tick_ps(int8_t freq_fine)
{
	/* 25e6 ps * 10000 / (10000 + 15 ff), rounded */
	const uint64_t den = (uint64_t)(10000 + 15 * (int32_t)freq_fine);
	return (uint32_t)((25000000ull * 10000ull + den / 2u) / den);
}

void hoov_tsmap_init(hoov_tsmap_t *m, int8_t freq_fine)
{
	m->tick_ps = hoov_tsmap_tick_ps(freq_fine);
	m->anchor_imu = 0;
	m->anchor_dev = 0;
	m->valid = false;
	m->creep_shift = 4;
}

uint32_t hoov_tsmap_map(const hoov_tsmap_t *m, uint32_t imu)
{
	const int64_t dticks = (int32_t)(imu - m->anchor_imu);
	const int64_t dps = dticks * (int64_t)m->tick_ps;
	/* round to nearest us, symmetric */
	const int64_t dus = dps >= 0 ? (dps + 500000) / 1000000 : -((-dps + 500000) / 1000000);
	return m->anchor_dev + (uint32_t)dus;
}

void hoov_tsmap_observe(hoov_tsmap_t *m, uint32_t imu, uint32_t dev_us)
{
	if (!m->valid) {
		m->anchor_imu = imu;
		m->anchor_dev = dev_us;
		m->valid = true;
		return;
	}
	const uint32_t pred = hoov_tsmap_map(m, imu);
	const int32_t err = (int32_t)(dev_us - pred);
	m->anchor_imu = imu;
	if (err <= 0 || err > (int32_t)HOOV_TSMAP_MAX_LATE_US) {
		/* earlier than predicted: the map was late; or later than any read latency: the map
		 * is stale (long pause, clock jump) */
		m->anchor_dev = dev_us;
	} else {
		m->anchor_dev = pred + (uint32_t)(err >> m->creep_shift);
	}
}
