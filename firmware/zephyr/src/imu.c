/* LSM6DSOX on SPI: the portable driver's bus callbacks and the INT1 (FIFO watermark) interrupt. */
#include <errno.h>

#include <zephyr/device.h>
#include <zephyr/drivers/gpio.h>
#include <zephyr/drivers/spi.h>
#include <zephyr/logging/log.h>

#include "app.h"

LOG_MODULE_REGISTER(hoov_imu, LOG_LEVEL_INF);

#define IMU_NODE DT_NODELABEL(imu)

/* SPI mode 3, MSB first, 8-bit words (LSM6DSOX data sheet; Zephyr lsm6dso driver uses the same) */
static const struct spi_dt_spec imu_spi =
	SPI_DT_SPEC_GET(IMU_NODE, SPI_OP_MODE_MASTER | SPI_WORD_SET(8) | SPI_MODE_CPOL | SPI_MODE_CPHA, 0);
static const struct gpio_dt_spec imu_int1 = GPIO_DT_SPEC_GET(IMU_NODE, int1_gpios);
static struct gpio_callback int1_cb;

static int bus_read(void *handle, uint8_t reg, uint8_t *buf, size_t len)
{
	ARG_UNUSED(handle);
	uint8_t cmd = reg | 0x80u; /* read */
	const struct spi_buf tx = {.buf = &cmd, .len = 1};
	const struct spi_buf_set txs = {.buffers = &tx, .count = 1};
	struct spi_buf rx[2] = {{.buf = NULL, .len = 1}, {.buf = buf, .len = len}};
	const struct spi_buf_set rxs = {.buffers = rx, .count = 2};
	return spi_transceive_dt(&imu_spi, &txs, &rxs);
}

static int bus_write(void *handle, uint8_t reg, const uint8_t *buf, size_t len)
{
	ARG_UNUSED(handle);
	uint8_t cmd = reg & 0x7Fu;
	const struct spi_buf tx[2] = {{.buf = &cmd, .len = 1}, {.buf = (void *)buf, .len = len}};
	const struct spi_buf_set txs = {.buffers = tx, .count = 2};
	return spi_write_dt(&imu_spi, &txs);
}

static void bus_delay_us(void *handle, uint32_t us)
{
	ARG_UNUSED(handle);
	k_busy_wait(us);
}

static void int1_isr(const struct device *port, struct gpio_callback *cb, gpio_port_pins_t pins)
{
	ARG_UNUSED(port);
	ARG_UNUSED(cb);
	ARG_UNUSED(pins);
	k_sem_give(&g_imu_wake); /* no SPI in interrupt context: the IMU thread reads the FIFO */
}

int hoov_imu_init(hoov_bus_t *bus)
{
	if (!spi_is_ready_dt(&imu_spi) || !gpio_is_ready_dt(&imu_int1)) {
		LOG_ERR("IMU SPI bus or INT1 GPIO not ready");
		return -ENODEV;
	}
	int r = gpio_pin_configure_dt(&imu_int1, GPIO_INPUT);
	if (r == 0) {
		r = gpio_pin_interrupt_configure_dt(&imu_int1, GPIO_INT_EDGE_TO_ACTIVE);
	}
	if (r == 0) {
		gpio_init_callback(&int1_cb, int1_isr, BIT(imu_int1.pin));
		r = gpio_add_callback_dt(&imu_int1, &int1_cb);
	}
	bus->read = bus_read;
	bus->write = bus_write;
	bus->delay_us = bus_delay_us;
	bus->handle = NULL;
	return r;
}
