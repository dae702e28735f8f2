/* Protocol, COBS, CRC and serial receiver against the shared vectors (vectors.json). */
#include <string.h>

#include "hoov/cmd.h"
#include "hoov/cobs.h"
#include "hoov/crc16.h"
#include "hoov/protocol.h"
#include "hoov_vectors.h"
#include "test.h"

static void test_crc(void)
{
	for (size_t i = 0; i < N_VECS(CRC_VECS); i++) {
		CHECK_EQ(hoov_crc16(HOOV_CRC16_INIT, CRC_VECS[i].data, CRC_VECS[i].len), CRC_VECS[i].crc);
	}
	/* incremental == one shot */
	const uint8_t *d = CRC_VECS[0].data;
	CHECK_EQ(hoov_crc16(hoov_crc16(HOOV_CRC16_INIT, d, 4), d + 4, 5), 0x29B1);
}

static void test_cobs(void)
{
	uint8_t buf[300];
	size_t n = 0;
	for (size_t i = 0; i < N_VECS(COBS_VECS); i++) {
		const cobs_vec_t *v = &COBS_VECS[i];
		const size_t e = hoov_cobs_encode(v->dec, v->dec_len, buf, sizeof(buf));
		CHECK_EQ(e, v->enc_len);
		CHECK(memcmp(buf, v->enc, v->enc_len) == 0);
		CHECK(e <= HOOV_COBS_MAX_ENCODED(v->dec_len));
		CHECK_EQ(hoov_cobs_decode(v->enc, v->enc_len, buf, sizeof(buf), &n), HOOV_OK);
		CHECK_EQ(n, v->dec_len);
		CHECK(v->dec_len == 0u || memcmp(buf, v->dec, v->dec_len) == 0);
		/* too small output buffers are refused, never overrun */
		if (v->enc_len > 1u) {
			CHECK_EQ(hoov_cobs_encode(v->dec, v->dec_len, buf, v->enc_len - 1u), 0);
		}
		if (v->dec_len > 0u) {
			CHECK_EQ(hoov_cobs_decode(v->enc, v->enc_len, buf, v->dec_len - 1u, &n), HOOV_ERR_NOSPACE);
		}
	}
	const uint8_t bad1[] = {0x05, 0x11, 0x22}; /* code past the end */
	const uint8_t bad2[] = {0x03, 0x11, 0x00}; /* zero inside */
	CHECK_EQ(hoov_cobs_decode(bad1, sizeof(bad1), buf, sizeof(buf), &n), HOOV_ERR_COBS);
	CHECK_EQ(hoov_cobs_decode(bad2, sizeof(bad2), buf, sizeof(buf), &n), HOOV_ERR_COBS);
	CHECK_EQ(hoov_cobs_decode(bad1, 0, buf, sizeof(buf), &n), HOOV_ERR_COBS);
}

static void test_messages(void)
{
	uint8_t buf[HOOV_MAX_FRAME];
	for (size_t i = 0; i < N_VECS(MSG_VECS); i++) {
		const msg_vec_t *v = &MSG_VECS[i];
		hoov_msg_t m;
		CHECK_EQ(hoov_msg_decode(v->payload, v->payload_len, &m), HOOV_OK);
		CHECK(memcmp(&m, &v->msg, sizeof(m)) == 0);
		const int n = hoov_msg_encode(&v->msg, buf, sizeof(buf));
		CHECK_EQ(n, v->payload_len);
		CHECK(n > 0 && memcmp(buf, v->payload, v->payload_len) == 0);
		CHECK_EQ(hoov_msg_encode(&v->msg, buf, v->payload_len - 1u), HOOV_ERR_NOSPACE);
		const int f = hoov_msg_frame_serial(&v->msg, buf, sizeof(buf));
		CHECK_EQ(f, v->framed_len);
		CHECK(f > 0 && memcmp(buf, v->framed, v->framed_len) == 0);
		if (memcmp(&m, &v->msg, sizeof(m)) != 0) {
			printf("  message vector %s differs\n", v->name);
		}
	}
}

static void test_invalid(void)
{
	for (size_t i = 0; i < N_VECS(BAD_VECS); i++) {
		hoov_msg_t m;
		const int r = hoov_msg_decode(BAD_VECS[i].payload, BAD_VECS[i].len, &m);
		CHECK(r < 0);
		CHECK(strcmp(hoov_err_name(r), BAD_VECS[i].reason) == 0);
		if (strcmp(hoov_err_name(r), BAD_VECS[i].reason) != 0) {
			printf("  invalid vector %s: got %s want %s\n", BAD_VECS[i].name, hoov_err_name(r),
			       BAD_VECS[i].reason);
		}
	}
	/* encode refuses out-of-range fields */
	hoov_msg_t m;
	uint8_t buf[64];
	memset(&m, 0, sizeof(m));
	m.type = HOOV_MSG_HAPTIC;
	m.u.haptic.frequency_hz = 10;
	m.u.haptic.cycles = 1;
	m.u.haptic.decay_pct = 10;
	CHECK_EQ(hoov_msg_encode(&m, buf, sizeof(buf)), HOOV_ERR_VALUE);
	m.type = 0x42;
	CHECK_EQ(hoov_msg_encode(&m, buf, sizeof(buf)), HOOV_ERR_UNKNOWN_TYPE);
}

static void test_streams(void)
{
	static hoov_serial_rx_t rx;
	for (size_t i = 0; i < N_VECS(STREAM_VECS); i++) {
		const stream_vec_t *v = &STREAM_VECS[i];
		uint8_t types[16] = {0};
		size_t nt = 0;
		hoov_serial_rx_init(&rx);
		for (size_t k = 0; k < v->len; k++) {
			hoov_msg_t m;
			if (hoov_serial_rx_push_msg(&rx, v->data[k], &m) == 1 && nt < sizeof(types)) {
				types[nt++] = m.type;
			}
		}
		CHECK_EQ(nt, v->n_types);
		CHECK(memcmp(types, v->types, v->n_types) == 0);
		const hoov_rx_stats_t *s = &rx.stats;
		CHECK_EQ(s->frames_ok, v->stats.frames_ok);
		CHECK_EQ(s->bytes_in, v->len);
		const uint32_t got[] = {s->crc, s->cobs, s->length, s->unknown_type, s->value, s->version, s->oversized};
		const uint32_t want[] = {v->stats.crc,   v->stats.cobs,    v->stats.length,   v->stats.unknown_type,
					 v->stats.value, v->stats.version, v->stats.oversized};
		uint32_t extra = 0;
		for (size_t k = 0; k < 7u; k++) {
			if (want[k] != 0u) {
				CHECK_EQ(got[k], want[k]);
			} else {
				extra += got[k];
			}
		}
		CHECK_EQ(extra, v->any_error);
		if (nt != v->n_types || s->frames_ok != v->stats.frames_ok) {
			printf("  stream vector %s failed\n", v->name);
		}
	}
}

static void test_cmd_parser(void)
{
	hoov_cmd_stats_t st;
	hoov_cmd_result_t res;
	memset(&st, 0, sizeof(st));
	size_t n_cmd_ok = 0, n_bad = 0;
	for (size_t i = 0; i < N_VECS(MSG_VECS); i++) {
		const int r = hoov_cmd_parse(&st, MSG_VECS[i].payload, MSG_VECS[i].payload_len, 77u, &res);
		const uint8_t t = MSG_VECS[i].payload[0];
		if (t & 0x80u) {
			CHECK_EQ(r, HOOV_OK);
			CHECK_EQ(res.ack.status, HOOV_ACK_OK);
			CHECK_EQ(res.ack.cmd_type, t);
			CHECK_EQ(res.ack.t_rx, 77u);
			CHECK(memcmp(&res.cmd, &MSG_VECS[i].msg, sizeof(res.cmd)) == 0);
			n_cmd_ok++;
		} else {
			CHECK_EQ(r, HOOV_ERR_UNKNOWN_TYPE); /* device->host messages are not commands */
			CHECK_EQ(res.ack.status, HOOV_ACK_UNKNOWN_COMMAND);
			n_bad++;
		}
	}
	for (size_t i = 0; i < N_VECS(BAD_VECS); i++) {
		CHECK(hoov_cmd_parse(&st, BAD_VECS[i].payload, BAD_VECS[i].len, 1u, &res) != HOOV_OK);
		CHECK_EQ(res.send_ack, BAD_VECS[i].len >= 3u);
		if (BAD_VECS[i].len >= 3u) {
			CHECK(res.ack.status != HOOV_ACK_OK);
		}
		n_bad++;
	}
	CHECK(hoov_cmd_parse(&st, NULL, 0, 0, &res) != HOOV_OK);
	n_bad++;
	CHECK_EQ(st.accepted, n_cmd_ok);
	CHECK_EQ(st.rejected, n_bad);
	CHECK_EQ(st.bad_length + st.bad_param + st.unknown + st.too_short, st.rejected);
	CHECK(st.bad_param > 0u && st.bad_length > 0u && st.unknown > 0u && st.too_short > 0u);
}

static void test_rates(void)
{
	CHECK_EQ(hoov_rate_mhz(6, 17), 427313u);
	CHECK_EQ(hoov_rate_mhz(6, 0), 416688u);
	CHECK_EQ(hoov_rate_mhz(6, -128), 336684u);
	CHECK_EQ(hoov_rate_mhz(0, 0), 0u);
	CHECK_EQ(hoov_accel_sens_ng(8), 244000u);
	CHECK_EQ(hoov_gyro_sens_udps(2000), 70000u);
	CHECK_EQ(hoov_accel_sens_ng(3), 0u);
	for (size_t i = 0; i < N_VECS(MSG_VECS); i++) {
		if (MSG_VECS[i].msg.type == HOOV_MSG_HELLO) {
			const hoov_hello_t *h = &MSG_VECS[i].msg.u.hello;
			CHECK_EQ(hoov_rate_mhz(h->odr_code, h->freq_fine), h->sample_rate_mhz);
			CHECK_EQ(hoov_accel_sens_ng(h->accel_fs_g), h->accel_sens_ng);
			CHECK_EQ(hoov_gyro_sens_udps(h->gyro_fs_dps), h->gyro_sens_udps);
		}
	}
}

void test_protocol(void)
{
	test_crc();
	test_cobs();
	test_messages();
	test_invalid();
	test_streams();
	test_cmd_parser();
	test_rates();
}
