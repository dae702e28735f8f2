/* Minimal test harness for the core's unit tests (host, sanitizers, qemu-system-arm). */
#ifndef HOOV_TEST_H
#define HOOV_TEST_H

#include <stdio.h>

extern int g_checks, g_failures;

#define CHECK(cond)                                                                   \
	do {                                                                          \
		g_checks++;                                                           \
		if (!(cond)) {                                                        \
			g_failures++;                                                 \
			printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);        \
		}                                                                     \
	} while (0)

#define CHECK_EQ(a, b)                                                                          \
	do {                                                                                    \
		const long long va_ = (long long)(a), vb_ = (long long)(b);                     \
		g_checks++;                                                                     \
		if (va_ != vb_) {                                                               \
			g_failures++;                                                           \
			printf("FAIL %s:%d: %s == %s (%lld != %lld)\n", __FILE__, __LINE__, #a, #b, \
			       va_, vb_);                                                       \
		}                                                                               \
	} while (0)

void test_protocol(void);
void test_lsm6dsox(void);
void test_pipeline(void);
void test_haptic(void);

#endif
