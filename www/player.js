// The time player: Play/Pause runs through the horizon, the slider scrubs; the store's `time`
// is the index into the shown result's field_times (the views follow it). Sets app.player
// {toggle, step, scrub}.

import { $, sig } from './format.js';
import { t } from './i18n.js';

const PLAY_SECONDS = 6; // the whole horizon plays in this long
// With prefers-reduced-motion the horizon plays in this many jumps instead of an animation.
const REDUCED_STEPS = 10;
const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)');

export function setupPlayer(app) {
  const { store } = app;
  const play = $('play');
  const time = $('time');
  const timeValue = $('time-value');
  let playing = false;
  let lastFrame = 0;
  let position = 0; // fractional index while playing
  let frames = 0;
  let timer = 0; // the next jump, under reduced motion

  function showTime() {
    const { result, time: k } = store.get();
    const now = result?.sim.field_times[k] ?? 0;
    timeValue.textContent = `t = ${sig(now, 3)}`;
    time.setAttribute('aria-valuetext', `t = ${sig(now, 3)}`);
  }

  function setTime(k) {
    const K = store.get().result?.scenario.intervals ?? 0;
    store.set({ time: Math.max(0, Math.min(K, Math.round(k))) });
  }
  store.watch(['time'], ({ time: k }) => {
    time.value = String(k);
    showTime();
  });

  function setPlaying(on) {
    clearTimeout(timer);
    const { result } = store.get();
    playing = on && Boolean(result);
    play.textContent = t(playing ? 'page.play.pause' : 'page.play');
    play.setAttribute('aria-pressed', String(playing));
    if (playing) {
      if (store.get().time >= result.scenario.intervals) setTime(0);
      position = store.get().time;
      lastFrame = performance.now();
      if (reducedMotion.matches) timer = setTimeout(jump, (PLAY_SECONDS * 1000) / REDUCED_STEPS);
      else requestAnimationFrame(tick);
    }
  }

  // Reduced motion: a tenth of the horizon at a time, a still picture in between.
  function jump() {
    const { result } = store.get();
    if (!playing || !result) return;
    play.dataset.frames = String(++frames);
    const K = result.scenario.intervals;
    position = Math.min(K, position + K / REDUCED_STEPS);
    setTime(position);
    if (position >= K) setPlaying(false);
    else timer = setTimeout(jump, (PLAY_SECONDS * 1000) / REDUCED_STEPS);
  }

  function tick(now) {
    const { result } = store.get();
    if (!playing || !result) return;
    play.dataset.frames = String(++frames); // so a stopped player can be told from a slow one
    const K = result.scenario.intervals;
    position += ((now - lastFrame) / 1000 / PLAY_SECONDS) * K;
    lastFrame = now;
    setTime(Math.min(K, position));
    if (position >= K) setPlaying(false);
    else requestAnimationFrame(tick);
  }

  const step = (dk) => {
    setPlaying(false);
    setTime(store.get().time + dk);
  };
  const toggle = () => setPlaying(!playing);

  // A new result keeps the time, within its horizon.
  store.watch(['result'], ({ result: r, time: k }) => {
    const K = r.scenario.intervals;
    time.max = String(K);
    time.disabled = false;
    play.disabled = false;
    if (!store.set({ time: Math.min(k, K) })) showTime();
  });
  play.addEventListener('click', toggle);
  time.addEventListener('input', () => {
    setPlaying(false);
    setTime(Number(time.value));
  });

  app.player = {
    toggle,
    step,
    scrub(t) {
      const r = store.get().result;
      if (!r) return;
      setPlaying(false);
      setTime((t / r.scenario.horizon) * r.scenario.intervals);
    },
  };
}
