/* SPSC ring buffer. */
#include "hoov/ringbuf.h"

bool hoov_ring_init(hoov_ring_t *r, hoov_sample_t *storage, uint32_t capacity)
{
	if (storage == NULL || capacity < 2u || (capacity & (capacity - 1u)) != 0u) {
		return false;
	}
	r->buf = storage;
	r->mask = capacity - 1u;
	atomic_init(&r->head, 0u);
	atomic_init(&r->tail, 0u);
	atomic_init(&r->dropped, 0u);
	r->pending_gap = 0u;
	return true;
}

bool hoov_ring_push(hoov_ring_t *r, const hoov_sample_t *s)
{
	const uint32_t head = (uint32_t)atomic_load_explicit(&r->head, memory_order_relaxed);
	const uint32_t tail = (uint32_t)atomic_load_explicit(&r->tail, memory_order_acquire);
	if ((uint32_t)(head - tail) > r->mask) {
		atomic_fetch_add_explicit(&r->dropped, 1u, memory_order_relaxed);
		r->pending_gap++;
		return false;
	}
	r->buf[head & r->mask] = *s;
	if (r->pending_gap > 0u) {
		const uint32_t g = r->pending_gap + s->gap_before;
		r->buf[head & r->mask].gap_before = (uint16_t)(g > 0xFFFFu ? 0xFFFFu : g);
		r->pending_gap = 0u;
	}
	atomic_store_explicit(&r->head, (uint32_t)(head + 1u), memory_order_release);
	return true;
}

bool hoov_ring_pop(hoov_ring_t *r, hoov_sample_t *s)
{
	const uint32_t tail = (uint32_t)atomic_load_explicit(&r->tail, memory_order_relaxed);
	const uint32_t head = (uint32_t)atomic_load_explicit(&r->head, memory_order_acquire);
	if (head == tail) {
		return false;
	}
	*s = r->buf[tail & r->mask];
	atomic_store_explicit(&r->tail, (uint32_t)(tail + 1u), memory_order_release);
	return true;
}

uint32_t hoov_ring_count(hoov_ring_t *r)
{
	const uint32_t head = (uint32_t)atomic_load_explicit(&r->head, memory_order_acquire);
	const uint32_t tail = (uint32_t)atomic_load_explicit(&r->tail, memory_order_acquire);
	return (uint32_t)(head - tail);
}

uint32_t hoov_ring_dropped(hoov_ring_t *r)
{
	return (uint32_t)atomic_load_explicit(&r->dropped, memory_order_relaxed);
}
