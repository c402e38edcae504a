/* The network guard of the swarm link: refuse any Cyclone DDS configuration that could reach the
 * real network (GUIDE.md 6). Plain string scanning of the XML (comments removed first). */
#include "amigo_swarm/link.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

int amigo_link_in_test_netns(void)
{
    /* A test-created namespace is a named one (ip netns add amigo_...): /run/netns/amigo* is a bind
     * mount of that namespace, so its inode equals that of our /proc/self/ns/net. (Comparing with
     * /proc/1/ns/net is not possible where PID 1 is not ours to inspect.) */
    struct stat self;
    if (stat("/proc/self/ns/net", &self) != 0) return 0;
    DIR *d = opendir("/run/netns");
    if (d == NULL) return 0;
    int found = 0;
    struct dirent *e;
    while (!found && (e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, "amigo", 5) != 0) continue;
        char path[300];
        struct stat ns;
        snprintf(path, sizeof path, "/run/netns/%s", e->d_name);
        if (stat(path, &ns) == 0 && ns.st_dev == self.st_dev && ns.st_ino == self.st_ino) found = 1;
    }
    closedir(d);
    return found;
}

amigo_status amigo_link_config_resolve(const char *config, char *buf, size_t cap, amigo_errbuf *eb)
{
    if (config == NULL || buf == NULL) return amigo_errbuf_set(eb, AMIGO_ERR_NULL, "no configuration");
    while (isspace((unsigned char)*config)) ++config;
    if (*config == '\0') return amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "empty configuration");
    if (*config == '<') {
        size_t n = strlen(config);
        if (n + 1 > cap) return amigo_errbuf_set(eb, AMIGO_ERR_CAPACITY, "configuration longer than %zu bytes", cap - 1);
        memcpy(buf, config, n + 1);
        return AMIGO_OK;
    }
    const char *path = config;
    if (strncmp(path, "file://", 7) == 0) path += 7;
    if (strchr(path, ',') != NULL)
        return amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "a list of configurations is not accepted (give one): %s", config);
    FILE *f = fopen(path, "rb");
    if (f == NULL) return amigo_errbuf_set(eb, AMIGO_ERR_IO, "cannot open configuration %s", path);
    size_t n = fread(buf, 1, cap - 1, f);
    int more = fgetc(f) != EOF;
    int err = ferror(f);
    fclose(f);
    if (err) return amigo_errbuf_set(eb, AMIGO_ERR_IO, "cannot read configuration %s", path);
    if (more) return amigo_errbuf_set(eb, AMIGO_ERR_CAPACITY, "configuration %s longer than %zu bytes", path, cap - 1);
    buf[n] = '\0';
    return AMIGO_OK;
}

/* the value of attribute 'name' inside the tag starting at 'tag' (up to '>'), into out */
static int attr(const char *tag, const char *name, char *out, size_t cap)
{
    const char *end = strchr(tag, '>');
    size_t nl = strlen(name);
    for (const char *p = tag; p && *p && (!end || p < end); ++p) {
        if (strncasecmp(p, name, nl) == 0 && (p == tag || isspace((unsigned char)p[-1]))) {
            const char *q = p + nl;
            while (isspace((unsigned char)*q)) ++q;
            if (*q != '=') continue;
            ++q;
            while (isspace((unsigned char)*q)) ++q;
            char quote = *q;
            if (quote != '"' && quote != '\'') continue;
            ++q;
            const char *e = strchr(q, quote);
            if (!e) return 0;
            size_t n = (size_t)(e - q);
            if (n >= cap) n = cap - 1;
            memcpy(out, q, n);
            out[n] = '\0';
            return 1;
        }
    }
    return 0;
}

/* text between <tag> and </ (trimmed), starting at the '<' of the opening tag */
static int element_text(const char *open, char *out, size_t cap)
{
    const char *gt = strchr(open, '>');
    if (!gt) return 0;
    if (gt > open && gt[-1] == '/') { out[0] = '\0'; return 1; }
    const char *b = gt + 1, *e = strchr(b, '<');
    if (!e) return 0;
    while (b < e && isspace((unsigned char)*b)) ++b;
    while (e > b && isspace((unsigned char)e[-1])) --e;
    size_t n = (size_t)(e - b);
    if (n >= cap) n = cap - 1;
    memcpy(out, b, n);
    out[n] = '\0';
    return 1;
}

static int parse_ipv4(const char *s, unsigned v[4])
{
    int used = -1;
    if (sscanf(s, "%3u.%3u.%3u.%3u%n", &v[0], &v[1], &v[2], &v[3], &used) != 4 || used < 0) return 0;
    if (s[used] != '\0' && s[used] != ':') return 0; /* an optional :port */
    for (int i = 0; i < 4; ++i)
        if (v[i] > 255) return 0;
    return 1;
}

static int is_loopback(const char *s)
{
    unsigned v[4];
    if (strcasecmp(s, "localhost") == 0 || strcasecmp(s, "lo") == 0) return 1;
    return parse_ipv4(s, v) && v[0] == 127;
}

static int is_private(const char *s)
{
    unsigned v[4];
    if (!parse_ipv4(s, v)) return 0;
    return v[0] == 10 || (v[0] == 172 && v[1] >= 16 && v[1] <= 31) || (v[0] == 192 && v[1] == 168) || v[0] == 127;
}

/* find the next '<Name' (exact element name) at or after p */
static const char *find_tag(const char *p, const char *name)
{
    size_t n = strlen(name);
    while ((p = strchr(p, '<')) != NULL) {
        if (strncasecmp(p + 1, name, n) == 0) {
            char c = p[1 + n];
            if (c == '>' || c == '/' || isspace((unsigned char)c)) return p;
        }
        ++p;
    }
    return NULL;
}

amigo_status amigo_link_guard_check_ns(const char *config_xml, int in_test_netns, amigo_errbuf *eb)
{
    if (config_xml == NULL) return amigo_errbuf_set(eb, AMIGO_ERR_NULL, "no configuration");
    size_t len = strlen(config_xml);
    if (len >= AMIGO_LINK_CONFIG_MAX) return amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "configuration too long");
    char *x = malloc(len + 1);
    if (x == NULL) return amigo_errbuf_set(eb, AMIGO_ERR_NOMEM, "out of memory");
    /* strip comments */
    size_t o = 0;
    for (size_t i = 0; i < len;) {
        if (strncmp(config_xml + i, "<!--", 4) == 0) {
            const char *e = strstr(config_xml + i + 4, "-->");
            if (!e) break;
            i = (size_t)(e - config_xml) + 3;
        } else x[o++] = config_xml[i++];
    }
    x[o] = '\0';
    amigo_status st = AMIGO_OK;
    char v[256];
    int n_mc = 0, n_if = 0, n_peer = 0;
    const char *p;
    if (find_tag(x, "CycloneDDS") == NULL && find_tag(x, "Domain") == NULL) {
        st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "not a Cyclone DDS configuration (no <CycloneDDS>/<Domain>)");
        goto done;
    }
    for (p = x; (p = find_tag(p, "AllowMulticast")) != NULL; ++p) {
        ++n_mc;
        if (!element_text(p, v, sizeof v) || strcasecmp(v, "false") != 0) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "multicast must be off (<AllowMulticast>false</AllowMulticast>), found '%s'", v);
            goto done;
        }
    }
    if (n_mc == 0) {
        st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "the configuration must say <AllowMulticast>false</AllowMulticast>");
        goto done;
    }
    for (p = x; (p = find_tag(p, "NetworkInterface")) != NULL; ++p) {
        ++n_if;
        if (attr(p, "autodetermine", v, sizeof v) && strcasecmp(v, "true") == 0) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "autodetermine=\"true\" would pick a real network interface");
            goto done;
        }
        int has = 0;
        if (attr(p, "name", v, sizeof v)) {
            has = 1;
            if (!is_loopback(v) && !in_test_netns) {
                st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "interface '%s' is not loopback (allowed only inside a test network namespace)", v);
                goto done;
            }
        }
        if (attr(p, "address", v, sizeof v)) {
            has = 1;
            if (!is_loopback(v) && !(in_test_netns && is_private(v))) {
                st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "interface address '%s' is not loopback%s", v,
                                      in_test_netns ? " or private" : " (private addresses only inside a test network namespace)");
                goto done;
            }
        }
        if (!has) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "a <NetworkInterface> without name or address");
            goto done;
        }
    }
    for (p = x; (p = find_tag(p, "NetworkInterfaceAddress")) != NULL; ++p) {
        ++n_if;
        if (!element_text(p, v, sizeof v) || v[0] == '\0' || strcasecmp(v, "auto") == 0) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "interface '%s' would let DDS pick a real network interface", v);
            goto done;
        }
        if (!is_loopback(v) && !in_test_netns) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "interface '%s' is not loopback (allowed only inside a test network namespace)", v);
            goto done;
        }
    }
    if (n_if == 0) {
        st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "the configuration must name the interface (loopback, or a test namespace's veth)");
        goto done;
    }
    for (p = x; (p = find_tag(p, "Peer")) != NULL; ++p) {
        ++n_peer;
        if (!attr(p, "address", v, sizeof v)) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "a <Peer> without address");
            goto done;
        }
        if (!is_loopback(v) && !(in_test_netns && is_private(v))) {
            st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "peer '%s' is not on loopback%s", v,
                                  in_test_netns ? " or a private address" : " (private peers only inside a test network namespace)");
            goto done;
        }
    }
    /* network partitions map topics to their own (possibly unicast, possibly remote) addresses */
    if (find_tag(x, "NetworkPartition") != NULL || find_tag(x, "NetworkPartitions") != NULL) {
        st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "network partitions (their own addresses) are not accepted");
        goto done;
    }
    if (n_peer == 0) {
        st = amigo_errbuf_set(eb, AMIGO_ERR_PARAM, "the configuration must list unicast peers (<Peers><Peer address=\"127.0.0.1\"/></Peers>)");
        goto done;
    }
done:
    free(x);
    return st;
}

amigo_status amigo_link_guard_check(const char *config_xml, amigo_errbuf *eb)
{
    return amigo_link_guard_check_ns(config_xml, amigo_link_in_test_netns(), eb);
}
