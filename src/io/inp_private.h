/* Private helpers of the deck writer (src/io/inp_write.c), exposed for its tests. */
#ifndef FOOTFE_INP_PRIVATE_H
#define FOOTFE_INP_PRIVATE_H

/* CalculiX reads a number from at most 20 characters of a field. */
enum { FF_INP_FIELD_WIDTH = 20 };

/* Write x into buf (at least 32 bytes) as the shortest decimal text that reads back to exactly x
 * (at most 17 significant digits, compact exponent). If that text is longer than
 * FF_INP_FIELD_WIDTH, write instead the most precise text that fits (relative change below 5e-15
 * for magnitudes above 1e-85, below 5e-14 under it). Returns 1 if the text reads back exactly,
 * 0 if it was rounded. */
int ff_inp_format_double(double x, char *buf);

#endif
