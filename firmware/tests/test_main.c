/* Test runner: prints "N checks, M failed" and returns non-zero on failure. */
#include <stdio.h>

#include "test.h"

int g_checks, g_failures;

int main(void)
{
	test_protocol();
	test_lsm6dsox();
	test_pipeline();
	test_haptic();
	printf("hoov core tests: %d checks, %d failed\n", g_checks, g_failures);
	return g_failures == 0 ? 0 : 1;
}
