/* hoov_sim: the wristband firmware logic (firmware/core) on POSIX, with a FAKE LSM6DSOX register
 * file playing motion at the IMU's true (trimmed) rate, streaming COBS frames to stdout, a new
 * pseudo-terminal (--pty, prints the slave path) or an existing tty (--port PATH), and obeying
 * haptic/config/ping commands read from the same link. Knocks are logged with their device times
 * and PCM samples (--log).
 *
 * Two clocks, as on the nRF52840: "true" time (real time, or simulated sample time with --fast)
 * paces the FAKE IMU and the simulated I2S (the 32 MHz crystal), and device time is read from a
 * modelled device clock (--clock): `us` (1 us resolution), `rtc` (what the Zephyr app reads:
 * k_uptime_ticks() of a 32768 Hz RTC converted with k_ticks_to_us_floor64, 30.5 us steps) or
 * `frozen` (a clock that never advances: what k_cycle_get_64() gives on the nRF RTC timer), starting at
 * --clock-start-us (wraps at 2^32) and running --clock-ppm fast against true time. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "fake_lsm6dsox.h"
#include "hoov/audioclock.h"
#include "hoov/band.h"
#include "hoov/protocol.h"

#define FW_MAJOR 0
#define FW_MINOR 1
#define FW_PATCH 0
#define AUDIO_BLOCK 8u          /* samples per simulated I2S block: 1 ms at 8 kHz */
#define AUDIO_BLOCK_US 1000u    /* true (I2S crystal) time per block */
#define AUDIO_DEPTH_US 1000u    /* a block is queued one block before it plays */
#define AUDIO_LATENCY_US 2000u  /* earliest knock start after now: the depth + the block being queued */
#define RTC_HZ 32768u           /* nRF52 CONFIG_SYS_CLOCK_TICKS_PER_SEC */

enum sim_clock { CLOCK_US, CLOCK_RTC, CLOCK_FROZEN };
static enum sim_clock g_clock = CLOCK_US;
static uint32_t g_clock_start;
static double g_clock_ppm;

/* device time (us, wraps at 2^32) at true time t seconds */
static uint32_t device_us(double t)
{
	const double d = t * (1.0 + g_clock_ppm * 1e-6);
	switch (g_clock) {
	case CLOCK_RTC: {
		const uint64_t ticks = (uint64_t)floor(d * RTC_HZ); /* k_uptime_ticks() */
		return g_clock_start + (uint32_t)(ticks * 1000000u / RTC_HZ); /* k_ticks_to_us_floor64 */
	}
	case CLOCK_FROZEN:
		return g_clock_start;
	default:
		return g_clock_start + (uint32_t)(uint64_t)llround(d * 1e6);
	}
}
#define HELLO_PERIOD_US 5000000u

typedef struct {
	double *v; /* n x 6: ax ay az (m/s^2) gx gy gz (rad/s) */
	size_t n;
} motion_t;

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
	(void)sig;
	g_stop = 1;
}

static void usage(void)
{
	fprintf(stderr,
		"usage: hoov_sim [--pty | --port PATH] [--duration S] [--fast] [--motion FILE.csv]\n"
		"                [--log FILE] [--device-id N] [--freq-fine N] [--spf N] [--wait-host]\n"
		"                [--stats FILE] [--clock us|rtc|frozen] [--clock-start-us N] [--clock-ppm P]\n"
		"                [--knock-every S] [--knock-shake A] [--no-audio-lock] [--fake-odd-parity]\n"
		"  --pty          create a pseudo-terminal, print its slave path on stdout, stream there\n"
		"  --port PATH    stream to an existing tty/pty\n"
		"  (neither)      stream to stdout, commands from stdin\n"
		"  --duration S   stop after S seconds of device time (0 = until SIGINT/SIGTERM)\n"
		"  --fast         as fast as possible (device time = simulated sample time)\n"
		"  --motion FILE  CSV of SI samples at the device rate: ax,ay,az,gx,gy,gz per line\n"
		"                 (m/s^2, rad/s; '#' comments; looped); default: built-in synthetic motion\n"
		"  --wait-host    start streaming only after the host's first valid command (pty default)\n"
		"  --stats FILE   write final counters as key=value lines\n"
		"  --clock C      device clock model: us (default), rtc (32768 Hz RTC, as on the nRF52), frozen\n"
		"  --clock-start-us N  device time at start (e.g. 4294000000 to cross the 2^32 wrap)\n"
		"  --clock-ppm P  device clock rate error against the IMU/I2S clock, ppm\n"
		"  --knock-every S  issue a HAPTIC (delay 20 ms) every S s of true time, as if a host sent it\n"
		"  --knock-shake A  FAKE coupling of the actuator into the accelerometer: while a knock plays, a\n"
		"                 170 Hz sine of A m/s^2 on the sensor z axis (default 0: none)\n"
		"  --no-audio-lock  label audio blocks by adding 1 ms per block (no lock to the device clock)\n"
		"  --fake-odd-parity  the FAKE IMU sets TAG_PARITY to odd parity (counted, not dropped)\n");
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int load_motion(const char *path, motion_t *m)
{
	FILE *f = fopen(path, "r");
	char line[512];
	size_t cap = 4096;
	size_t lineno = 0;
	if (f == NULL) {
		fprintf(stderr, "hoov_sim: cannot open motion file %s: %s\n", path, strerror(errno));
		return -1;
	}
	m->v = malloc(cap * 6 * sizeof(double));
	m->n = 0;
	while (m->v != NULL && fgets(line, sizeof(line), f) != NULL) {
		double s[6];
		char *p = line;
		lineno++;
		while (*p == ' ' || *p == '\t') {
			p++;
		}
		if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0' || (*p >= 'a' && *p <= 'z')) {
			continue; /* comment, blank or header line */
		}
		for (int k = 0; k < 6; k++) {
			char *end = NULL;
			s[k] = strtod(p, &end);
			if (end == p || !isfinite(s[k])) {
				fprintf(stderr, "hoov_sim: %s:%zu: expected 6 finite numbers\n", path, lineno);
				fclose(f);
				return -1;
			}
			p = end;
			while (*p == ',' || *p == ' ' || *p == '\t') {
				p++;
			}
		}
		if (m->n == cap) {
			cap *= 2;
			double *nv = realloc(m->v, cap * 6 * sizeof(double));
			if (nv == NULL) {
				break;
			}
			m->v = nv;
		}
		memcpy(&m->v[m->n * 6], s, sizeof(s));
		m->n++;
	}
	fclose(f);
	if (m->v == NULL || m->n == 0) {
		fprintf(stderr, "hoov_sim: motion file %s has no samples\n", path);
		return -1;
	}
	return 0;
}

/* Built-in synthetic motion: the wrist rolls +-0.5 rad at 0.5 Hz under gravity, with a pinch-like
 * acceleration transient (decaying 60 Hz burst, 12 m/s^2) every 2 s. */
static void synthetic(uint64_t k, double rate, double acc[3], double gyro[3])
{
	const double t = (double)k / rate;
	const double w = 2.0 * M_PI * 0.5;
	const double phi = 0.5 * sin(w * t);
	const double dphi = 0.5 * w * cos(w * t);
	acc[0] = 0.0;
	acc[1] = 9.80665 * sin(phi);
	acc[2] = 9.80665 * cos(phi);
	gyro[0] = dphi;
	gyro[1] = 0.05 * sin(2.0 * M_PI * 0.13 * t);
	gyro[2] = -0.03;
	const double tp = fmod(t, 2.0) - 1.0;
	if (tp >= 0.0 && tp < 0.05) {
		acc[0] += 12.0 * exp(-tp / 0.01) * sin(2.0 * M_PI * 60.0 * tp);
	}
}

/* FAKE mechanical coupling (--knock-shake): while the band's knock plays (its scheduled start to end,
 * device time t_us), the actuator shakes the accelerometer with a 170 Hz sine of amp m/s^2 on sensor z */
static void knock_coupling(hoov_band_t *b, uint32_t t_us, double amp, double acc[3])
{
	const uint32_t s = (uint32_t)atomic_load(&b->knock_start);
	const uint32_t e = (uint32_t)atomic_load(&b->knock_end);
	if (e != s && (int32_t)(t_us - s) >= 0 && (int32_t)(e - t_us) > 0) {
		acc[2] += amp * sin(2.0 * M_PI * 170.0 * (double)(t_us - s) * 1e-6);
	}
}

static int write_all(int fd, const uint8_t *p, size_t n, uint64_t *bytes)
{
	while (n > 0) {
		const ssize_t w = write(fd, p, n);
		if (w < 0) {
			if (errno == EINTR) {
				continue;
			}
			if (errno == EAGAIN) {
				struct pollfd pf = {fd, POLLOUT, 0};
				(void)poll(&pf, 1, 100);
				continue;
			}
			return -1;
		}
		p += w;
		n -= (size_t)w;
		*bytes += (uint64_t)w;
	}
	return 0;
}

static int send_msg(int fd, const hoov_msg_t *m, uint64_t *bytes, uint64_t *frames)
{
	uint8_t buf[HOOV_MAX_FRAME];
	const int n = hoov_msg_frame_serial(m, buf, sizeof(buf));
	if (n < 0) {
		fprintf(stderr, "hoov_sim: cannot encode message type 0x%02x: %s\n", m->type, hoov_err_name(n));
		return -1;
	}
	(*frames)++;
	return write_all(fd, buf, (size_t)n, bytes);
}

static void set_raw(int fd)
{
	struct termios t;
	if (tcgetattr(fd, &t) == 0) {
		cfmakeraw(&t);
		(void)tcsetattr(fd, TCSANOW, &t);
	}
}

int main(int argc, char **argv)
{
	const char *port = NULL, *motion_path = NULL, *log_path = NULL, *stats_path = NULL;
	bool use_pty = false, fast = false, wait_host = false;
	double duration = 0.0;
	uint64_t device_id = 0x484F4F5653494DULL; /* "HOOVSIM" */
	int freq_fine = 17;
	int spf = 4;
	double knock_every = 0.0;
	double knock_shake = 0.0; /* m/s^2 */
	bool audio_lock = true;
	bool odd_parity = false;

	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		const bool has = i + 1 < argc;
		if (strcmp(a, "--pty") == 0) {
			use_pty = true;
		} else if (strcmp(a, "--fast") == 0) {
			fast = true;
		} else if (strcmp(a, "--wait-host") == 0) {
			wait_host = true;
		} else if (strcmp(a, "--port") == 0 && has) {
			port = argv[++i];
		} else if (strcmp(a, "--duration") == 0 && has) {
			duration = strtod(argv[++i], NULL);
		} else if (strcmp(a, "--motion") == 0 && has) {
			motion_path = argv[++i];
		} else if (strcmp(a, "--log") == 0 && has) {
			log_path = argv[++i];
		} else if (strcmp(a, "--stats") == 0 && has) {
			stats_path = argv[++i];
		} else if (strcmp(a, "--device-id") == 0 && has) {
			device_id = strtoull(argv[++i], NULL, 0);
		} else if (strcmp(a, "--freq-fine") == 0 && has) {
			freq_fine = atoi(argv[++i]);
		} else if (strcmp(a, "--spf") == 0 && has) {
			spf = atoi(argv[++i]);
		} else if (strcmp(a, "--clock") == 0 && has) {
			const char *c = argv[++i];
			if (strcmp(c, "us") == 0) {
				g_clock = CLOCK_US;
			} else if (strcmp(c, "rtc") == 0) {
				g_clock = CLOCK_RTC;
			} else if (strcmp(c, "frozen") == 0) {
				g_clock = CLOCK_FROZEN;
			} else {
				fprintf(stderr, "hoov_sim: --clock us|rtc|frozen\n");
				return 2;
			}
		} else if (strcmp(a, "--clock-start-us") == 0 && has) {
			g_clock_start = (uint32_t)strtoul(argv[++i], NULL, 0);
		} else if (strcmp(a, "--clock-ppm") == 0 && has) {
			g_clock_ppm = strtod(argv[++i], NULL);
		} else if (strcmp(a, "--knock-every") == 0 && has) {
			knock_every = strtod(argv[++i], NULL);
		} else if (strcmp(a, "--knock-shake") == 0 && has) {
			knock_shake = strtod(argv[++i], NULL);
		} else if (strcmp(a, "--no-audio-lock") == 0) {
			audio_lock = false;
		} else if (strcmp(a, "--fake-odd-parity") == 0) {
			odd_parity = true;
		} else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
			usage();
			return 0;
		} else {
			fprintf(stderr, "hoov_sim: bad argument %s\n", a);
			usage();
			return 2;
		}
	}
	if (freq_fine < -128 || freq_fine > 127 || spf < 1 || spf > 8 || duration < 0.0 || !isfinite(duration)) {
		fprintf(stderr, "hoov_sim: --freq-fine must be -128..127, --spf 1..8, --duration >= 0\n");
		return 2;
	}
	if (!(knock_shake >= 0.0 && knock_shake <= 100.0)) {
		fprintf(stderr, "hoov_sim: --knock-shake must be 0..100 m/s^2\n");
		return 2;
	}
	if (use_pty && port != NULL) {
		fprintf(stderr, "hoov_sim: --pty and --port are exclusive\n");
		return 2;
	}

	motion_t motion = {NULL, 0};
	if (motion_path != NULL && load_motion(motion_path, &motion) != 0) {
		return 1;
	}
	FILE *log = NULL;
	if (log_path != NULL) {
		log = fopen(log_path, "w");
		if (log == NULL) {
			fprintf(stderr, "hoov_sim: cannot open log %s: %s\n", log_path, strerror(errno));
			return 1;
		}
		setvbuf(log, NULL, _IOLBF, 0); /* line-buffered: complete lines even if killed */
		fprintf(log, "# hoov_sim haptic log v1: device times in us\n"
			     "# cmd,<id>,<t_rx_us>,<t_start_us>,<frequency_hz>,<cycles>,<amplitude>,<decay_pct>,<delay_us>\n"
			     "# knock,<id>,<t_first_sample_us>  (time of x[0] as actually rendered)\n"
			     "# underrun,<t_block_due_us>,<t_now_us>  (the process stalled past the audio queue)\n"
			     "# pcm,<t_block_us>,<s0> <s1> ... (8 kHz blocks that carry knock audio)\n");
	}

	int in_fd = STDIN_FILENO, out_fd = STDOUT_FILENO, slave_fd = -1;
	if (use_pty) {
		const int m = posix_openpt(O_RDWR | O_NOCTTY);
		if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
			fprintf(stderr, "hoov_sim: cannot create a pty: %s\n", strerror(errno));
			return 1;
		}
		const char *name = ptsname(m);
		slave_fd = open(name, O_RDWR | O_NOCTTY); /* kept open: raw mode, and no EIO without a reader */
		if (slave_fd >= 0) {
			set_raw(slave_fd);
		}
		printf("%s\n", name);
		fflush(stdout);
		in_fd = out_fd = m;
		wait_host = true;
	} else if (port != NULL) {
		const int fd = open(port, O_RDWR | O_NOCTTY);
		if (fd < 0) {
			fprintf(stderr, "hoov_sim: cannot open %s: %s\n", port, strerror(errno));
			return 1;
		}
		set_raw(fd);
		in_fd = out_fd = fd;
	}
	(void)fcntl(in_fd, F_SETFL, fcntl(in_fd, F_GETFL) | O_NONBLOCK);
	signal(SIGINT, on_signal);
	signal(SIGTERM, on_signal);
	signal(SIGPIPE, SIG_IGN);

	static fake_lsm6dsox_t fake;
	static hoov_band_t band;
	static hoov_sample_t ring[512]; /* 1.2 s at 427 Hz */
	static hoov_serial_rx_t rx;
	fake_lsm6dsox_init(&fake, (int8_t)freq_fine);
	fake.odd_parity = odd_parity;
	const hoov_bus_t bus = {fake_lsm6dsox_read, fake_lsm6dsox_write, NULL, &fake};
	const hoov_band_info_t info = {FW_MAJOR, FW_MINOR, FW_PATCH, device_id, HOOV_LINK_FLAG_SERIAL, AUDIO_LATENCY_US, NULL};
	if (hoov_band_init(&band, &bus, ring, 512, &info, device_us(0.0)) != HOOV_OK) {
		return 1;
	}
	band.spf = (uint8_t)spf;
	band.battery_mv = 4000;
	band.extra_status_flags = HOOV_STATUS_FLAG_USB_POWER;
	hoov_serial_rx_init(&rx);

	uint64_t bytes_out = 0, frames_out = 0, imu_frames = 0, samples_out = 0, samples_made = 0, knocks = 0;
	bool streaming = false;
	const double t_start = now_s();
	double rate = 0.0;
	/* simulated I2S: block k plays from true time i2s_t0 + k ms (its own crystal); it is queued
	 * AUDIO_DEPTH_US before that and labelled with a device time by the audio clock */
	hoov_audio_clock_t aclock;
	hoov_audio_clock_init(&aclock, AUDIO_BLOCK_US, AUDIO_DEPTH_US);
	uint64_t i2s_block = 0;
	uint32_t audio_next = 0; /* --no-audio-lock: the label of the next block */
	double next_knock = knock_every;
	uint16_t auto_id = 0x8000u;
	uint64_t knocks_played = 0, audio_anchors = 0;
	double knock_err_max = 0.0, knock_err_sum = 0.0;
	int pending_knock_id = -1;
	int rc = 0;

	const uint8_t sync = 0;
	if (!wait_host) {
		if (write_all(out_fd, &sync, 1, &bytes_out) != 0 || hoov_band_start_imu(&band) != HOOV_OK) {
			fprintf(stderr, "hoov_sim: start failed\n");
			return 1;
		}
		streaming = true;
		hoov_msg_t hello;
		hoov_band_hello(&band, &hello);
		(void)send_msg(out_fd, &hello, &bytes_out, &frames_out);
	}
	rate = fake_lsm6dsox_odr_hz(&fake);

	while (!g_stop) {
		double elapsed = fast ? (double)samples_made / rate : now_s() - t_start;
		uint32_t now_us = device_us(elapsed);
		hoov_msg_t m;
		if (duration > 0.0 && elapsed >= duration) {
			break;
		}
		/* 1. the sensor: every sample that is due by now (FAKE register file) */
		if (streaming) {
			const uint64_t due = fast ? samples_made + 1u : (uint64_t)floor(elapsed * rate);
			while (samples_made < due) {
				double a[3], g[3];
				if (motion.n > 0) {
					const double *s = &motion.v[(samples_made % motion.n) * 6];
					memcpy(a, s, sizeof(a));
					memcpy(g, s + 3, sizeof(g));
				} else {
					synthetic(samples_made, rate, a, g);
				}
				if (knock_shake > 0.0) {
					knock_coupling(&band, device_us((double)samples_made / rate), knock_shake, a);
				}
				fake_lsm6dsox_step_si(&fake, a, g);
				samples_made++;
			}
			if (fast) { /* device time advances with the samples made */
				elapsed = (double)samples_made / rate;
				now_us = device_us(elapsed);
			}
			/* 2. INT1 (FIFO watermark) -> burst read -> ring -> frames */
			if (fake_lsm6dsox_int1(&fake)) {
				if (hoov_band_imu_service(&band, now_us) < 0) {
					fprintf(stderr, "hoov_sim: IMU service failed\n");
					rc = 1;
					break;
				}
			}
			while (hoov_band_next_frame(&band, 8, &m) == 1) {
				imu_frames++;
				samples_out += m.u.imu.n;
				if (send_msg(out_fd, &m, &bytes_out, &frames_out) != 0) {
					g_stop = 1;
					break;
				}
			}
			if (hoov_band_status_due(&band, now_us)) {
				hoov_band_status(&band, now_us, &m);
				(void)send_msg(out_fd, &m, &bytes_out, &frames_out);
			}
			if (hoov_band_hello_due(&band, now_us, HELLO_PERIOD_US)) {
				hoov_band_hello(&band, &m);
				(void)send_msg(out_fd, &m, &bytes_out, &frames_out);
			}
		}
		/* 2b. a HAPTIC as if a host sent it (--knock-every): same path as a received command */
		if (streaming && knock_every > 0.0 && elapsed >= next_knock) {
			hoov_msg_t cmd;
			uint8_t pl[HOOV_MAX_PAYLOAD];
			memset(&cmd, 0, sizeof(cmd));
			cmd.type = HOOV_MSG_HAPTIC;
			cmd.u.haptic = (hoov_haptic_cmd_t){.id = auto_id++, .frequency_hz = 170, .cycles = 4,
							   .amplitude = 200, .decay_pct = 10, .delay_us = 20000};
			const int len = hoov_msg_encode(&cmd, pl, sizeof(pl));
			hoov_msg_t replies[2];
			const size_t nrep = len > 0 ? hoov_band_command(&band, pl, (size_t)len, now_us, replies, 2) : 0u;
			for (size_t r = 0; r < nrep; r++) {
				(void)send_msg(out_fd, &replies[r], &bytes_out, &frames_out);
			}
			if (nrep > 0 && replies[0].type == HOOV_MSG_ACK && replies[0].u.ack.status == HOOV_ACK_OK) {
				pending_knock_id = replies[0].u.ack.cmd_id;
				knocks++;
				if (log != NULL) {
					fprintf(log, "cmd,%u,%" PRIu32 ",%" PRIu32 ",170,4,200,10,20000\n", replies[0].u.ack.cmd_id,
						replies[0].u.ack.t_rx, replies[0].u.ack.t_start);
				}
			}
			next_knock += knock_every;
		}
		/* 3. commands from the host */
		uint8_t inbuf[512];
		const ssize_t got = read(in_fd, inbuf, sizeof(inbuf));
		for (ssize_t i = 0; i < got; i++) {
			const uint8_t *payload = NULL;
			size_t len = 0;
			if (hoov_serial_rx_push(&rx, inbuf[i], &payload, &len) != 1) {
				continue;
			}
			hoov_msg_t replies[2];
			uint8_t copy[HOOV_MAX_PAYLOAD];
			memcpy(copy, payload, len);
			if (!streaming) {
				/* the host is there (a CDC-ACM device would see DTR): start the stream */
				if (write_all(out_fd, &sync, 1, &bytes_out) != 0 || hoov_band_start_imu(&band) != HOOV_OK) {
					rc = 1;
					g_stop = 1;
					break;
				}
				streaming = true;
				hoov_band_hello(&band, &m);
				(void)send_msg(out_fd, &m, &bytes_out, &frames_out);
			}
			const size_t nrep = hoov_band_command(&band, copy, len, now_us, replies, 2);
			for (size_t r = 0; r < nrep; r++) {
				(void)send_msg(out_fd, &replies[r], &bytes_out, &frames_out);
			}
			if (nrep > 0 && replies[0].type == HOOV_MSG_ACK && replies[0].u.ack.cmd_type == HOOV_MSG_HAPTIC &&
			    replies[0].u.ack.status == HOOV_ACK_OK) {
				pending_knock_id = replies[0].u.ack.cmd_id;
				knocks++;
				if (log != NULL) {
					fprintf(log, "cmd,%u,%" PRIu32 ",%" PRIu32 ",%u,%u,%u,%u,%u\n", replies[0].u.ack.cmd_id,
						replies[0].u.ack.t_rx, replies[0].u.ack.t_start, copy[3] | (copy[4] << 8), copy[5],
						copy[6], copy[7], copy[8] | (copy[9] << 8));
				}
			}
		}
		/* 4. the simulated I2S: queue every block whose queue time (true time) has come */
		(void)hoov_band_amp_poll(&band, now_us);
		const double i2s_t0 = 0.0;
		if ((double)(i2s_block + 1u) * AUDIO_BLOCK_US * 1e-6 + i2s_t0 < elapsed - 0.002) {
			/* the host process stalled past the audio queue (an I2S underrun on hardware): log it,
			 * skip the blocks that were due, the audio clock re-anchors */
			const uint64_t skip_to = (uint64_t)((elapsed - i2s_t0) * 1e6 / AUDIO_BLOCK_US);
			if (log != NULL) {
				fprintf(log, "underrun,%" PRIu32 ",%" PRIu32 "\n",
					device_us(i2s_t0 + (double)i2s_block * AUDIO_BLOCK_US * 1e-6), now_us);
			}
			i2s_block = skip_to;
			hoov_audio_clock_stop(&aclock);
			audio_next = now_us;
		}
		for (;;) {
			const double t_play = i2s_t0 + (double)i2s_block * AUDIO_BLOCK_US * 1e-6; /* true s */
			const double t_queue = t_play - AUDIO_DEPTH_US * 1e-6;
			if (t_queue > elapsed) {
				break;
			}
			uint32_t label;
			if (audio_lock) {
				label = hoov_audio_clock_next(&aclock, device_us(t_queue > 0.0 ? t_queue : 0.0));
			} else {
				if (i2s_block == 0u || (int32_t)(audio_next - device_us(t_queue)) < 0) {
					audio_next = device_us(t_queue) + AUDIO_DEPTH_US; /* re-anchor only when late */
				}
				label = audio_next;
				audio_next += AUDIO_BLOCK_US;
			}
			int16_t blk[AUDIO_BLOCK];
			const bool was_pending = band.haptic.pending;
			const uint32_t want = band.haptic.start;
			const bool active = hoov_band_render_audio(&band, label, blk, AUDIO_BLOCK);
			if (active && was_pending && !band.haptic.pending) {
				/* where x[0] really plays (true time) against where the ACK said (device time
				 * mapped back through the device clock model) */
				const int32_t dt = (int32_t)(want - label);
				const uint32_t off = dt > 0 ? ((uint32_t)dt * HOOV_HAPTIC_FS_HZ + 500000u) / 1000000u : 0u;
				const double t_heard = t_play + (double)off / HOOV_HAPTIC_FS_HZ;
				const double t_meant = (double)(uint32_t)(want - g_clock_start) * 1e-6 / (1.0 + g_clock_ppm * 1e-6);
				const double err = fabs(t_heard - t_meant) * 1e6;
				knocks_played++;
				knock_err_sum += err;
				knock_err_max = err > knock_err_max ? err : knock_err_max;
				if (log != NULL) {
					fprintf(log, "knock,%d,%" PRIu32 "\n", pending_knock_id,
						label + off * 1000000u / HOOV_HAPTIC_FS_HZ);
				}
			}
			if (active && log != NULL) {
				fprintf(log, "pcm,%" PRIu32 ",", label);
				for (unsigned k = 0; k < AUDIO_BLOCK; k++) {
					fprintf(log, "%d%c", blk[k], k + 1u < AUDIO_BLOCK ? ' ' : '\n');
				}
			}
			i2s_block++;
		}
		audio_anchors = aclock.anchors;
		/* 5. pace: sleep until the next sample is due or input arrives (at most 0.5 ms) */
		if (!fast) {
			double next_due = (double)(samples_made + 1u) / rate - (now_s() - t_start);
			if (!streaming) {
				next_due = 0.01;
			}
			int timeout_ms = (int)(next_due * 1000.0);
			timeout_ms = timeout_ms < 0 ? 0 : (timeout_ms > 1 ? 1 : timeout_ms);
			struct pollfd pf = {in_fd, POLLIN, 0};
			(void)poll(&pf, 1, timeout_ms);
		}
	}
	/* flush a partial batch so the host sees every sample made */
	if (streaming) {
		hoov_msg_t m;
		(void)hoov_band_imu_service(&band, device_us(fast ? (double)samples_made / rate : now_s() - t_start));
		while (hoov_band_next_frame(&band, 8, &m) == 1) {
			imu_frames++;
			samples_out += m.u.imu.n;
			(void)send_msg(out_fd, &m, &bytes_out, &frames_out);
		}
		if (hoov_framer_flush(&band.framer, &m.u.imu)) {
			m.type = HOOV_MSG_IMU_BATCH;
			imu_frames++;
			samples_out += m.u.imu.n;
			(void)send_msg(out_fd, &m, &bytes_out, &frames_out);
		}
	}
	if (slave_fd >= 0 && !g_stop) {
		/* normal end (--duration): let the reader take everything before the pty goes away
		 * (our own slave fd sees the queue), at most 3 s; on SIGTERM/SIGINT exit at once */
		for (int i = 0; i < 300; i++) {
			int queued = 0;
			if (ioctl(slave_fd, FIONREAD, &queued) != 0 || queued == 0) {
				break;
			}
			usleep(10000);
		}
	}
	const double wall = now_s() - t_start;
	if (stats_path != NULL) {
		FILE *s = fopen(stats_path, "w");
		if (s != NULL) {
			fprintf(s,
				"samples_made=%" PRIu64 "\nsamples_sent=%" PRIu64 "\nimu_frames=%" PRIu64 "\nframes=%" PRIu64
				"\nbytes=%" PRIu64 "\nrate_hz=%.6f\nwall_s=%.3f\nfifo_overruns=%u\nring_drops=%" PRIu32
				"\nunpaired=%" PRIu32 "\ncmd_accepted=%" PRIu32 "\ncmd_rejected=%" PRIu32 "\nrx_crc=%" PRIu32
				"\nrx_cobs=%" PRIu32 "\nrx_oversized=%" PRIu32 "\nknocks=%" PRIu64 "\nknocks_played=%" PRIu64
				"\nknock_err_max_us=%.1f\nknock_err_mean_us=%.1f\naudio_anchors=%" PRIu64 "\nbad_parity=%" PRIu32
				"\ndevice_time_end=%" PRIu32 "\n",
				samples_made, samples_out, imu_frames, frames_out, bytes_out, rate, wall, band.fifo_overruns,
				hoov_ring_dropped(&band.ring), band.parser.stats.unpaired, band.cmd_stats.accepted,
				band.cmd_stats.rejected, rx.stats.crc, rx.stats.cobs, rx.stats.oversized, knocks, knocks_played,
				knock_err_max, knocks_played ? knock_err_sum / (double)knocks_played : 0.0, audio_anchors,
				band.parser.stats.bad_parity, device_us(fast ? (double)samples_made / rate : now_s() - t_start));
			fclose(s);
		}
	}
	if (log != NULL) {
		fclose(log);
	}
	free(motion.v);
	return rc;
}
