/* Haptic knock renderer (decaying sine into 16-bit mono PCM blocks for I2S) and its scheduler,
 * plus MAX98357A amplifier enable/shutdown sequencing. Single-precision float (the Cortex-M4F has
 * an FPU) with a recursive oscillator; no libm. */
#ifndef HOOV_HAPTIC_H
#define HOOV_HAPTIC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hoov/protocol.h"

#define HOOV_HAPTIC_FS_HZ 8000u /* I2S frame rate, Hz: exact on the nRF52840 (32 MHz / 125 / 32) */

typedef struct {
	float amp;      /* current envelope x oscillator scale, PCM LSB */
	float r;        /* envelope ratio per sample */
	float c2;       /* 2 cos(w) */
	float s1, s2;   /* sin(w (i-1)), sin(w (i-2)) */
	uint32_t n;     /* samples in the knock */
	uint32_t i;     /* next sample */
} hoov_knock_t;

/* Prepare a knock: N = round(cycles * fs / f) samples of A r^i sin(2 pi f i / fs), r^N = decay/100,
 * A = amplitude/255 * 32767; x[0] = 0 and x[N-1] forced to 0. HOOV_ERR_VALUE on invalid params. */
int hoov_knock_init(hoov_knock_t *k, const hoov_haptic_cmd_t *cmd, uint32_t fs_hz);
/* Render up to `n` samples; returns how many were written (fewer at the end of the knock). */
size_t hoov_knock_render(hoov_knock_t *k, int16_t *out, size_t n);
bool hoov_knock_done(const hoov_knock_t *k);

/* Scheduler: places a knock at a device time inside a stream of I2S blocks. */
typedef struct {
	hoov_knock_t knock;
	uint32_t start;   /* device time of the first sample, us */
	uint32_t fs_hz;
	bool pending;     /* scheduled, not started */
	bool playing;
} hoov_haptic_t;

void hoov_haptic_init(hoov_haptic_t *h, uint32_t fs_hz);
/* Schedule `cmd` at device time t_start (us); replaces a knock in progress. */
int hoov_haptic_trigger(hoov_haptic_t *h, const hoov_haptic_cmd_t *cmd, uint32_t t_start);
/* Fill a block that starts playing at device time t_block (us): zeros, then the knock from its
 * start sample on. Returns true if any knock sample is in this block (HAPTIC_ACTIVE). */
bool hoov_haptic_render(hoov_haptic_t *h, uint32_t t_block, int16_t *out, size_t n);
bool hoov_haptic_busy(const hoov_haptic_t *h);

/* ---- MAX98357A SD_MODE sequencing ----
 * SD_MODE: > 1.4 V = on, left channel; < 0.16 V = shutdown (data sheet thresholds, 3.3 V GPIO).
 * Pop-free order: start the I2S clocks (zeros) first, raise SD_MODE after clk_to_sd_us (Linux
 * maxim,max98357a binding: "5ms is sufficient"), wait sd_to_ready_us for the amplifier to turn on
 * (UNVERIFIED against the data sheet: default 10 ms, conservative), play; on idle: SD_MODE low
 * first, stop the clocks sd_to_stop_us later. */
typedef enum { HOOV_AMP_OFF, HOOV_AMP_CLOCKS, HOOV_AMP_ON, HOOV_AMP_STOPPING } hoov_amp_state_t;

typedef struct {
	uint32_t clk_to_sd_us;  /* clocks running -> SD_MODE high, us */
	uint32_t sd_to_ready_us;/* SD_MODE high -> output valid, us */
	uint32_t idle_off_us;   /* no knock for this long -> shut down, us (0 = never) */
	uint32_t sd_to_stop_us; /* SD_MODE low -> clocks stop, us */
} hoov_amp_config_t;

typedef struct {
	hoov_amp_config_t cfg;
	hoov_amp_state_t state;
	uint32_t t_state; /* device time the state was entered, us */
	uint32_t t_last;  /* last use, us */
} hoov_amp_t;

typedef struct {
	bool i2s_run; /* I2S clocks must run (zeros when idle) */
	bool sd_mode; /* SD_MODE pin level */
} hoov_amp_outputs_t;

hoov_amp_config_t hoov_amp_default_config(void);
void hoov_amp_init(hoov_amp_t *a, const hoov_amp_config_t *cfg, uint32_t now);
/* Ask for the amplifier (a knock is coming, or keep-alive while armed). Returns the earliest device
 * time at which audio is audible. */
uint32_t hoov_amp_request(hoov_amp_t *a, uint32_t now);
/* Advance the state machine; returns the pin/clock levels to apply now. */
hoov_amp_outputs_t hoov_amp_poll(hoov_amp_t *a, uint32_t now);

#endif
