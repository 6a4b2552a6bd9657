/* Reading a whole file and counting a text in it, for the tests that check
 * what the program wrote (report pages, YAML texts). */
#ifndef LEV_TEST_TEXT_FILE_H
#define LEV_TEST_TEXT_FILE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The file's bytes with a NUL after them (the caller frees), their count in
 * *len when len is not NULL; NULL when the file cannot be read. */
static inline char *text_file_read(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *s = NULL;
    long n = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (s = malloc((size_t)n + 1)) &&
        fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    fclose(f);
    if (s) {
        s[n] = '\0';
        if (len)
            *len = (size_t)n;
    }
    return s;
}

/* How many times what stands in s, not overlapping. */
static inline int text_count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, what)); p += strlen(what))
        n++;
    return n;
}

#endif
