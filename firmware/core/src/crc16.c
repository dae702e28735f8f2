/* CRC-16/CCITT-FALSE, nibble table (32 bytes of flash, 2 lookups per byte). */
#include "hoov/crc16.h"

static const uint16_t crc_nibble[16] = {
	0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50A5, 0x60C6, 0x70E7,
	0x8108, 0x9129, 0xA14A, 0xB16B, 0xC18C, 0xD1AD, 0xE1CE, 0xF1EF,
};

uint16_t hoov_crc16(uint16_t crc, const uint8_t *data, size_t len)
{
	for (size_t i = 0; i < len; i++) {
		crc = (uint16_t)((crc << 4) ^ crc_nibble[((crc >> 12) ^ (data[i] >> 4)) & 0x0Fu]);
		crc = (uint16_t)((crc << 4) ^ crc_nibble[((crc >> 12) ^ (data[i] & 0x0Fu)) & 0x0Fu]);
	}
	return crc;
}
