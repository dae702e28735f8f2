/* Error codes shared by the core (negative int); 0 = OK. Names match PROTOCOL.md reasons. */
#ifndef HOOV_ERROR_H
#define HOOV_ERROR_H

enum hoov_err {
	HOOV_OK = 0,
	HOOV_ERR_LENGTH = -1,       /* payload length wrong for its type */
	HOOV_ERR_UNKNOWN_TYPE = -2, /* unknown message type */
	HOOV_ERR_VALUE = -3,        /* field out of range */
	HOOV_ERR_VERSION = -4,      /* protocol version not spoken */
	HOOV_ERR_CRC = -5,          /* serial CRC mismatch */
	HOOV_ERR_COBS = -6,         /* malformed COBS */
	HOOV_ERR_OVERSIZED = -7,    /* serial frame longer than the maximum */
	HOOV_ERR_NOSPACE = -8,      /* output buffer too small */
	HOOV_ERR_BUS = -9,          /* bus callback failed */
	HOOV_ERR_ID = -10,          /* WHO_AM_I mismatch */
	HOOV_ERR_TIMEOUT = -11,     /* device did not respond in time */
	HOOV_ERR_ARG = -12,         /* invalid argument (NULL, bad size) */
};

/* Short lowercase name of an error ("crc", "length", ...), "ok" for 0. */
const char *hoov_err_name(int err);

#endif
