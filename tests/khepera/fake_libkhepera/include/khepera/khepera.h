/* Test double of libkhepera 2.1: exactly the declarations coop's Khepera IV backend uses, with
 * the same signatures, constants and header path as K-Team's <khepera/khepera.h>. Not K-Team's
 * code; see fake_control.hpp for what the double records. */
#ifndef COOP_FAKE_LIBKHEPERA_H
#define COOP_FAKE_LIBKHEPERA_H

#ifdef __cplusplus
extern "C" {
#endif

#define KB_VERSION 2
#define KB_REVISION 1

/* knet.h */
#define KNET_BUS_I2C 0
typedef struct knet_dev_s knet_dev_t;
extern knet_dev_t* knet_open(const char* device, int preferred_bus, int argc, char* argv[]);
extern void knet_close(knet_dev_t* dev);

/* kb_khepera4.h */
enum {
  kh4RegIdle = 0,
  kh4RegSpeed = 1,
  kh4RegSpeedProfile = 2,
  kh4RegPosition = 3,
  kh4RegSOpenLoop = 4
};
extern int kh4_init(int argc, char* argv[]);
extern int kh4_battery_status(char*, knet_dev_t*);
extern int kh4_SetRGBLeds(char, char, char, char, char, char, char, char, char, knet_dev_t*);
extern int kh4_SetMode(int, knet_dev_t*);
extern int kh4_SetSpeedProfile(char, char, char, char, int, knet_dev_t*);
extern int kh4_set_speed(int, int, knet_dev_t*);
extern int kh4_proximity_ir(char*, knet_dev_t*);

/* kb_camera.h */
extern int kb_camera_init(unsigned int* width, unsigned int* height);
extern void kb_camera_release(void);
extern int kb_captureStart(void);
extern int kb_captureStop(void);
extern int kb_frameRead(unsigned char* output);

#ifdef __cplusplus
}
#endif

#endif /* COOP_FAKE_LIBKHEPERA_H */
