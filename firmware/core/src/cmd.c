/* Command parser. */
#include "hoov/cmd.h"

#include <string.h>

int hoov_cmd_parse(hoov_cmd_stats_t *st, const uint8_t *payload, size_t len, uint32_t t_rx,
		   hoov_cmd_result_t *res)
{
	memset(res, 0, sizeof(*res));
	res->ack.t_rx = t_rx;
	res->ack.t_start = t_rx;
	if (payload == NULL || len < 3u) {
		st->rejected++;
		st->too_short++;
		if (payload != NULL && len >= 1u) {
			res->ack.cmd_type = payload[0];
		}
		return HOOV_ERR_LENGTH;
	}
	res->ack.cmd_type = payload[0];
	res->ack.cmd_id = (uint16_t)(payload[1] | ((uint16_t)payload[2] << 8));
	res->send_ack = true;
	int r;
	if (payload[0] != HOOV_MSG_HAPTIC && payload[0] != HOOV_MSG_CONFIG && payload[0] != HOOV_MSG_PING) {
		r = HOOV_ERR_UNKNOWN_TYPE; /* includes device->host types sent to the device */
	} else {
		r = hoov_msg_decode(payload, len, &res->cmd);
	}
	switch (r) {
	case HOOV_OK:
		st->accepted++;
		res->ack.status = HOOV_ACK_OK;
		return HOOV_OK;
	case HOOV_ERR_LENGTH:
		st->bad_length++;
		res->ack.status = HOOV_ACK_BAD_LENGTH;
		break;
	case HOOV_ERR_UNKNOWN_TYPE:
		st->unknown++;
		res->ack.status = HOOV_ACK_UNKNOWN_COMMAND;
		break;
	default:
		st->bad_param++;
		res->ack.status = HOOV_ACK_BAD_PARAM;
		break;
	}
	st->rejected++;
	return r;
}
