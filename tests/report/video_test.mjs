// `evogait video` end to end: ffprobe reports the asked size, frame count and codec, and a
// middle frame is not a single colour; --gif makes a GIF; no ffmpeg: one line, exit 2, no file.
//   node tests/report/video_test.mjs EVOGAIT_BINARY WORK_DIR
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, rmSync } from 'node:fs';
import { resolve } from 'node:path';

const [bin, work] = process.argv.slice(2);
let failed = 0, passed = 0;
const check = (ok, what) => {
  if (ok) { passed++; console.log(`ok   ${what}`); } else { failed++; console.log(`FAIL ${what}`); }
};
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const run = resolve(work, 'run');
execFileSync(bin, ['learn', '--no-db', '--budget', '12', '--workers', '1', '--set', 'episode.duration=0.5',
  '--out', run, '--video'], { stdio: ['ignore', 'ignore', 'inherit'] });
// learn --video: best.mp4 in --out, as long as the episode (0.5 s at 25 frames/s).
const learned = JSON.parse(execFileSync('ffprobe', ['-v', 'error', '-count_frames', '-show_entries',
  'stream=codec_name,width,height,nb_read_frames', '-of', 'json', resolve(run, 'best.mp4')],
{ encoding: 'utf8' })).streams[0];
check(learned.codec_name === 'h264' && learned.width === 640 && Number(learned.nb_read_frames) === 13,
  `learn --video: ${learned.codec_name} ${learned.width}x${learned.height}, ${learned.nb_read_frames} frames`);

// MP4: 1.2 s at 25 frames/s = 30 frames of 320x240 H.264.
const mp4 = resolve(work, 'best.mp4');
const out = execFileSync(bin, ['video', run, '-o', mp4, '--seconds', '1.2', '--size', '320x240',
  '--json'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
const stats = JSON.parse(out);
check(stats.frames === 30 && stats.fps === 25, `--json: ${stats.frames} frames at ${stats.fps} frames/s`);
const probe = JSON.parse(execFileSync('ffprobe', ['-v', 'error', '-count_frames', '-select_streams',
  'v:0', '-show_entries', 'stream=codec_name,width,height,nb_read_frames', '-of', 'json', mp4],
{ encoding: 'utf8' })).streams[0];
check(probe.codec_name === 'h264', `codec ${probe.codec_name}`);
check(probe.width === 320 && probe.height === 240, `size ${probe.width}x${probe.height}`);
check(Number(probe.nb_read_frames) === 30, `${probe.nb_read_frames} frames`);
const frame = execFileSync('ffmpeg', ['-v', 'error', '-i', mp4, '-vf', 'select=eq(n\\,15)',
  '-frames:v', '1', '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-'], { maxBuffer: 1 << 24 });
const colours = new Set();
for (let i = 0; i + 2 < frame.length; i += 3) colours.add((frame[i] << 16) | (frame[i + 1] << 8) | frame[i + 2]);
check(frame.length === 320 * 240 * 3 && colours.size > 50, `middle frame has ${colours.size} colours`);
// The stage around the robot: a sky above (bluish, not MuJoCo's black), a checker floor below
// (two shades of grey-blue), the overlay's text at the top left (near-white glyphs on its dark
// box). Rows come top-down from ffmpeg.
const px = (x, y) => frame.slice(3 * (y * 320 + x), 3 * (y * 320 + x) + 3);
let sky = 0, skyAll = 0;
for (let x = 240; x < 320; x += 2) { const [r, , b] = px(x, 2); skyAll++; if (b > r + 15 && r > 60) sky++; }
check(sky === skyAll, `the top rows right of the overlay are sky: ${sky} of ${skyAll} pixels bluish`);
const shades = new Map();
for (let y = 200; y < 240; y += 2) {
  for (let x = 0; x < 320; x += 2) {
    const [r, g, b] = px(x, y);
    if (b >= r) { const k = Math.round((r + g + b) / 3 / 16); shades.set(k, (shades.get(k) ?? 0) + 1); }
  }
}
const big = [...shades.entries()].filter(([, n]) => n > 200).map(([k]) => k).sort((a, b) => a - b);
check(big.length >= 2 && big[big.length - 1] - big[0] >= 2,
  `the floor below is a checker: ${big.length} shades of more than 200 pixels (levels ${big.join(', ')})`);
let glyphs = 0;
for (let y = 0; y < 50; y++) for (let x = 0; x < 140; x++) { const [r, g, b] = px(x, y); if (r > 200 && g > 200 && b > 200) glyphs++; }
check(glyphs > 60, `the overlay's text at the top left: ${glyphs} near-white pixels`);

// GIF.
const gif = resolve(work, 'best.gif');
execFileSync(bin, ['video', run, '--gif', '-o', gif, '--seconds', '0.8'], { stdio: 'ignore' });
const g = JSON.parse(execFileSync('ffprobe', ['-v', 'error', '-count_frames', '-show_entries',
  'stream=codec_name,width,height,nb_read_frames', '-of', 'json', gif], { encoding: 'utf8' })).streams[0];
check(g.codec_name === 'gif' && g.width === 320 && g.height === 240, `gif ${g.codec_name} ${g.width}x${g.height}`);
// 50 Hz control over 3 = 16.7 frames/s (the whole divisor nearest 15): 0.8 s is 13 frames.
check(Number(g.nb_read_frames) === 13, `gif: ${g.nb_read_frames} frames (0.8 s at 16.7 frames/s)`);

// No ffmpeg on PATH: one clear line, exit 2, nothing written.
const none = resolve(work, 'none.mp4');
const r = spawnSync(bin, ['video', run, '-o', none], { env: { ...process.env, PATH: '/nonexistent' },
  encoding: 'utf8' });
check(r.status === 2, `no ffmpeg: exit ${r.status}`);
check(r.stderr.trim() === 'evogait: video: ffmpeg not found on PATH (install the Debian package ' +
  'ffmpeg: scripts/install-deps)', `no ffmpeg: message '${r.stderr.trim()}'`);
check(!existsSync(none) && !existsSync(none + '.tmp'), 'no ffmpeg: nothing written');
const bad = spawnSync(bin, ['video', run, '-o', none, '--size', '641x480'], { encoding: 'utf8' });
check(bad.status === 2 && bad.stderr.includes('--size: width and height must be even numbers from 16 to 4096, got 641x480'),
  `odd size refused: ${bad.stderr.trim()}`);

rmSync(work, { recursive: true, force: true });
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
