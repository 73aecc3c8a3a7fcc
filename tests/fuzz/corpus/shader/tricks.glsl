#ifdef BLINN
/* あ */ while (x) { #define Y \
}
