/* Single-producer single-consumer ring of samples (IMU thread/ISR -> streaming thread).
 * Storage is supplied by the caller (no malloc); capacity must be a power of two.
 * <stdatomic.h> is used (C11, lock-free for 32-bit on Cortex-M4 and x86) so that the producer's
 * element store is visible before the index store (release/acquire), the one ordering an SPSC
 * ring needs between an interrupt or thread and another thread. */
#ifndef HOOV_RINGBUF_H
#define HOOV_RINGBUF_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hoov/framer.h"

typedef struct {
	hoov_sample_t *buf;
	uint32_t mask;          /* capacity - 1 */
	atomic_uint_fast32_t head; /* written by the producer only */
	atomic_uint_fast32_t tail; /* written by the consumer only */
	atomic_uint_fast32_t dropped; /* total samples refused because the ring was full */
	uint32_t pending_gap;   /* producer-private: drops not yet attached to a stored sample */
} hoov_ring_t;

/* capacity: power of two >= 2. Returns false otherwise. */
bool hoov_ring_init(hoov_ring_t *r, hoov_sample_t *storage, uint32_t capacity);
/* Producer: false (and dropped++) if full; the newest sample is refused, never a stored one. The
 * next stored sample carries the number refused before it in gap_before (saturating at 65535), so
 * the consumer knows exactly where the gap is. */
bool hoov_ring_push(hoov_ring_t *r, const hoov_sample_t *s);
/* Consumer: false if empty. */
bool hoov_ring_pop(hoov_ring_t *r, hoov_sample_t *s);
uint32_t hoov_ring_count(hoov_ring_t *r);
/* Total samples dropped since init (for STATUS). */
uint32_t hoov_ring_dropped(hoov_ring_t *r);

#endif
