/* hoov-edge wristband wire protocol v1 (firmware/PROTOCOL.md): messages, encode/decode, serial frames.
 * Little-endian packing is done byte by byte, so it is independent of the host's endianness and of
 * struct layout. No malloc; every buffer is supplied by the caller. */
#ifndef HOOV_PROTOCOL_H
#define HOOV_PROTOCOL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hoov/error.h"

#define HOOV_PROTOCOL_VERSION 1u
#define HOOV_MAX_PAYLOAD 244u /* bytes: ATT MTU 247 - 3 */
#define HOOV_CRC_SIZE 2u
#define HOOV_MAX_ENCODED (HOOV_MAX_PAYLOAD + HOOV_CRC_SIZE + 1u) /* COBS(payload + CRC), no delimiter */
#define HOOV_MAX_FRAME (HOOV_MAX_ENCODED + 1u)                  /* with the 0x00 delimiter */

enum hoov_msg_type {
	HOOV_MSG_HELLO = 0x01,
	HOOV_MSG_IMU_BATCH = 0x02,
	HOOV_MSG_STATUS = 0x03,
	HOOV_MSG_ACK = 0x04,
	HOOV_MSG_HAPTIC = 0x81,
	HOOV_MSG_CONFIG = 0x82,
	HOOV_MSG_PING = 0x83,
};

#define HOOV_HELLO_SIZE 36u
#define HOOV_IMU_HEADER_SIZE 17u
#define HOOV_IMU_SAMPLE_SIZE 12u
#define HOOV_IMU_MAX_SAMPLES 8u
#define HOOV_IMU_BATCH_SIZE(n) (HOOV_IMU_HEADER_SIZE + HOOV_IMU_SAMPLE_SIZE * (n))
#define HOOV_STATUS_SIZE 18u
#define HOOV_ACK_SIZE 13u
#define HOOV_HAPTIC_SIZE 10u
#define HOOV_CONFIG_SIZE 10u
#define HOOV_PING_SIZE 4u

/* IMU_BATCH flags */
#define HOOV_IMU_FLAG_FIFO_OVERRUN 0x01u
#define HOOV_IMU_FLAG_RING_OVERFLOW 0x02u
#define HOOV_IMU_FLAG_HAPTIC_ACTIVE 0x04u
#define HOOV_IMU_FLAG_CLIPPED 0x08u
#define HOOV_IMU_FLAG_STREAM_START 0x10u
/* STATUS flags */
#define HOOV_STATUS_FLAG_MTU_TOO_SMALL 0x01u
#define HOOV_STATUS_FLAG_USB_POWER 0x02u
#define HOOV_STATUS_FLAG_STREAMING 0x04u
#define HOOV_STATUS_FLAG_AMP_ENABLED 0x08u
/* HELLO link flags */
#define HOOV_LINK_FLAG_STREAMING 0x01u
#define HOOV_LINK_FLAG_BLE 0x02u
#define HOOV_LINK_FLAG_SERIAL 0x04u
/* PING flags */
#define HOOV_PING_FLAG_HELLO 0x01u

enum hoov_ack_status {
	HOOV_ACK_OK = 0,
	HOOV_ACK_BAD_LENGTH = 1,
	HOOV_ACK_BAD_PARAM = 2,
	HOOV_ACK_UNKNOWN_COMMAND = 3,
	HOOV_ACK_BUSY = 4,
};

typedef struct {
	uint8_t protocol_version;
	uint8_t fw_major, fw_minor, fw_patch;
	uint64_t device_id;
	uint8_t accel_fs_g;       /* +-g */
	uint16_t gyro_fs_dps;     /* +-dps */
	uint32_t accel_sens_ng;   /* nano-g per LSB */
	uint32_t gyro_sens_udps;  /* micro-dps per LSB */
	uint8_t odr_code;         /* LSM6DSOX ODR code, 6 = 417 Hz */
	int8_t freq_fine;         /* INTERNAL_FREQ_FINE, 0.15 % per LSB */
	uint32_t sample_rate_mhz; /* true sample rate, milli-Hz */
	uint32_t tick_ns;         /* device-time tick, ns */
	uint8_t samples_per_frame;
	uint8_t link_flags;
} hoov_hello_t;

typedef struct {
	uint8_t flags;
	uint16_t seq;
	uint32_t first_sample_index;
	uint32_t t0;        /* device time of sample 0, ticks */
	uint32_t period_ns; /* sample period, ns */
	uint8_t n;          /* 1..8 */
	int16_t samples[HOOV_IMU_MAX_SAMPLES][6]; /* ax, ay, az, gx, gy, gz raw LSB */
} hoov_imu_batch_t;

typedef struct {
	uint8_t status_flags;
	uint16_t battery_mv;       /* mV, 0 = unknown */
	uint16_t fifo_level;       /* FIFO words */
	uint16_t fifo_overruns;    /* events, wraps */
	uint16_t ring_drops;       /* samples, wraps */
	uint16_t cmd_rejected;     /* commands, wraps */
	int16_t temperature_cdeg;  /* 0.01 degC, INT16_MIN = unknown */
	uint32_t device_time;      /* ticks */
} hoov_status_t;

typedef struct {
	uint8_t cmd_type;
	uint16_t cmd_id;
	uint8_t status;   /* enum hoov_ack_status */
	uint32_t t_rx;    /* device time of receipt, ticks */
	uint32_t t_start; /* device time the knock starts (HAPTIC) or t_rx */
} hoov_ack_t;

typedef struct {
	uint16_t id;
	uint16_t frequency_hz; /* 20..1000 Hz */
	uint8_t cycles;        /* 1..32, cycles/frequency <= 0.2 s */
	uint8_t amplitude;     /* 0..255 of full-scale PCM */
	uint8_t decay_pct;     /* 1..100, envelope at the end in % of the start */
	uint16_t delay_us;     /* start delay after receipt, us */
} hoov_haptic_cmd_t;

typedef struct {
	uint16_t id;
	uint8_t stream_enable;     /* 0 / 1 */
	uint8_t samples_per_frame; /* 1..8 */
	uint16_t status_period_ms; /* 0 or 100..60000 ms */
	uint8_t accel_fs_g;        /* 2, 4, 8, 16 */
	uint16_t gyro_fs_dps;      /* 125, 250, 500, 1000, 2000 */
} hoov_config_cmd_t;

typedef struct {
	uint16_t id;
	uint8_t flags;
} hoov_ping_t;

typedef struct {
	uint8_t type; /* enum hoov_msg_type */
	union {
		hoov_hello_t hello;
		hoov_imu_batch_t imu;
		hoov_status_t status;
		hoov_ack_t ack;
		hoov_haptic_cmd_t haptic;
		hoov_config_cmd_t config;
		hoov_ping_t ping;
	} u;
} hoov_msg_t;

/* Range checks of PROTOCOL.md; return HOOV_OK or HOOV_ERR_VALUE / HOOV_ERR_VERSION. */
int hoov_msg_validate(const hoov_msg_t *m);

/* Encode a message into `out` (capacity `cap`). Returns the payload length (> 0) or a negative
 * hoov_err (HOOV_ERR_VALUE for out-of-range fields, HOOV_ERR_NOSPACE, HOOV_ERR_UNKNOWN_TYPE). */
int hoov_msg_encode(const hoov_msg_t *m, uint8_t *out, size_t cap);

/* Decode a payload. Returns HOOV_OK or HOOV_ERR_LENGTH / UNKNOWN_TYPE / VALUE / VERSION. */
int hoov_msg_decode(const uint8_t *payload, size_t len, hoov_msg_t *m);

/* Serial frame: COBS(payload || crc16_le) || 0x00. Returns the frame length or a negative hoov_err. */
int hoov_frame_serial(const uint8_t *payload, size_t len, uint8_t *out, size_t cap);

/* Encode + frame in one step into `out` (HOOV_MAX_FRAME bytes suffice). */
int hoov_msg_frame_serial(const hoov_msg_t *m, uint8_t *out, size_t cap);

/* Receive-side counters, by reason (PROTOCOL.md section 4). */
typedef struct {
	uint32_t frames_ok;
	uint32_t crc, cobs, length, unknown_type, value, version, oversized;
	uint32_t bytes_in;
} hoov_rx_stats_t;

/* Byte-at-a-time serial receiver: resyncs on 0x00, a bad frame costs only that frame. */
typedef struct {
	uint8_t buf[HOOV_MAX_ENCODED];
	uint8_t payload[HOOV_MAX_ENCODED]; /* decoded frame (payload + CRC) */
	size_t len;
	bool discarding;
	hoov_rx_stats_t stats;
} hoov_serial_rx_t;

void hoov_serial_rx_init(hoov_serial_rx_t *rx);

/* Push one byte. Returns 1 when a frame ended with a valid payload (payload and len point into `rx`,
 * valid until the next push), 0 when no frame ended, or a negative hoov_err when a frame ended
 * damaged (counted in rx->stats). Message-level checks are left to the caller (see below). */
int hoov_serial_rx_push(hoov_serial_rx_t *rx, uint8_t byte, const uint8_t **payload, size_t *len);

/* Like hoov_serial_rx_push, and also decodes the message: returns 1 with *m filled, 0, or negative
 * (message-level errors are counted in rx->stats too, frames_ok counts fully decoded messages). */
int hoov_serial_rx_push_msg(hoov_serial_rx_t *rx, uint8_t byte, hoov_msg_t *m);

/* Sensitivities of the LSM6DSOX data sheet for a full scale; 0 if not a valid full scale. */
uint32_t hoov_accel_sens_ng(uint8_t fs_g);
uint32_t hoov_gyro_sens_udps(uint16_t fs_dps);

/* True rate (mHz) for ODR code 6 (417 Hz) and a FREQ_FINE trim, integer formula of PROTOCOL.md. */
uint32_t hoov_rate_mhz(uint8_t odr_code, int8_t freq_fine);

#endif
