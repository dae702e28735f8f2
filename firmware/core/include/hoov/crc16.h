/* CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, xorout 0). PROTOCOL.md section 4. */
#ifndef HOOV_CRC16_H
#define HOOV_CRC16_H

#include <stddef.h>
#include <stdint.h>

#define HOOV_CRC16_INIT 0xFFFFu

/* Continue a CRC over `len` bytes; start with HOOV_CRC16_INIT. crc("123456789") == 0x29B1. */
uint16_t hoov_crc16(uint16_t crc, const uint8_t *data, size_t len);

#endif
