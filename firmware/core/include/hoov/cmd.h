/* Host -> device command parser: validates a payload (BLE write or decoded serial frame), counts
 * what it rejects, and prepares the ACK. */
#ifndef HOOV_CMD_H
#define HOOV_CMD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hoov/protocol.h"

typedef struct {
	uint32_t accepted;
	uint32_t rejected;       /* all rejections (the STATUS cmd_rejected counter) */
	uint32_t bad_length;
	uint32_t bad_param;
	uint32_t unknown;        /* unknown or device->host type */
	uint32_t too_short;      /* < 3 bytes: no id to acknowledge */
} hoov_cmd_stats_t;

typedef struct {
	hoov_msg_t cmd;  /* the command when accepted (type HAPTIC, CONFIG or PING) */
	hoov_ack_t ack;  /* status + ids; t_start = t_rx (the caller sets it for HAPTIC) */
	bool send_ack;   /* false only for inputs too short to carry an id */
} hoov_cmd_result_t;

/* Returns HOOV_OK for an accepted command, else the hoov_err of the rejection. */
int hoov_cmd_parse(hoov_cmd_stats_t *st, const uint8_t *payload, size_t len, uint32_t t_rx,
		   hoov_cmd_result_t *res);

#endif
