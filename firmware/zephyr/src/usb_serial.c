/* USB CDC-ACM: COBS/CRC frames (firmware/PROTOCOL.md section 4). Interrupt-driven UART API; the
 * host's DTR says a reader is attached (pyserial asserts DTR on open). */
#include <errno.h>
#include <string.h>

#include <zephyr/device.h>
#include <zephyr/drivers/uart.h>
#include <zephyr/logging/log.h>
#include <zephyr/sys/ring_buffer.h>

#include "app.h"
#include "hoov/protocol.h"

LOG_MODULE_REGISTER(hoov_serial, LOG_LEVEL_INF);

static const struct device *const cdc = DEVICE_DT_GET_ONE(zephyr_cdc_acm_uart);
/* 4 KB = ~60 IMU frames = 0.55 s of stream while the host is slow to read */
RING_BUF_DECLARE(tx_ring, 4096);
static hoov_serial_rx_t rx; /* ISR-private */
static bool was_open;

static void uart_isr(const struct device *dev, void *user_data)
{
	ARG_UNUSED(user_data);
	while (uart_irq_update(dev) && uart_irq_is_pending(dev)) {
		if (uart_irq_rx_ready(dev)) {
			uint8_t buf[64];
			const int n = uart_fifo_read(dev, buf, sizeof(buf));
			for (int i = 0; i < n; i++) {
				const uint8_t *payload;
				size_t len;
				if (hoov_serial_rx_push(&rx, buf[i], &payload, &len) == 1) {
					struct hoov_cmd_item item = {.link = HOOV_LINK_SERIAL};
					item.len = (uint8_t)MIN(len, sizeof(item.data));
					memcpy(item.data, payload, item.len);
					if (k_msgq_put(&g_cmd_q, &item, K_NO_WAIT) == 0) {
						k_sem_give(&g_imu_wake);
					}
				}
			}
		}
		if (uart_irq_tx_ready(dev)) {
			uint8_t *p;
			const uint32_t avail = ring_buf_get_claim(&tx_ring, &p, 64);
			if (avail == 0u) {
				uart_irq_tx_disable(dev);
			} else {
				const int sent = uart_fifo_fill(dev, p, (int)avail);
				ring_buf_get_finish(&tx_ring, sent > 0 ? (uint32_t)sent : 0u);
			}
		}
	}
}

int hoov_serial_init(void)
{
	if (!device_is_ready(cdc)) {
		LOG_ERR("CDC ACM device not ready");
		return -ENODEV;
	}
	hoov_serial_rx_init(&rx);
	uart_irq_callback_user_data_set(cdc, uart_isr, NULL);
	uart_irq_rx_enable(cdc);
	return 0;
}

static bool host_open(void)
{
	uint32_t dtr = 0;
	return uart_line_ctrl_get(cdc, UART_LINE_CTRL_DTR, &dtr) == 0 && dtr != 0u;
}

uint8_t hoov_serial_max_samples(void)
{
	return host_open() ? HOOV_IMU_MAX_SAMPLES : 0u;
}

int hoov_serial_send(const hoov_msg_t *m)
{
	uint8_t frame[HOOV_MAX_FRAME + 1];
	const bool open = host_open();
	int off = 0;
	if (!open) {
		was_open = false;
		return -ENOTCONN;
	}
	if (!was_open) {
		frame[off++] = 0x00; /* resync delimiter for a reader that just attached */
		was_open = true;
	}
	const int n = hoov_msg_frame_serial(m, frame + off, sizeof(frame) - (size_t)off);
	if (n < 0) {
		return -EINVAL;
	}
	/* whole frames only: a frame that does not fit is dropped (the index gap shows it) */
	if (ring_buf_space_get(&tx_ring) < (uint32_t)(n + off)) {
		return -ENOBUFS;
	}
	ring_buf_put(&tx_ring, frame, (uint32_t)(n + off));
	uart_irq_tx_enable(cdc);
	return 0;
}
