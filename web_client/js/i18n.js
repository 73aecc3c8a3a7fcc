// The page's own words in Japanese and English (parameter labels come from the schema's
// "title" and "x-title-ja"), and the language setting: "ja", "en" or "both", kept in
// localStorage.

export const STRINGS = {
  'app.subtitle': { ja: '照明の演習 — Phong 反射モデル', en: 'Lighting exercise — the Phong reflection model' },
  'lang.label': { ja: '表示言語', en: 'Language' },
  'lang.both': { ja: '両方', en: 'Both' },
  'large.label': { ja: '大きな文字', en: 'Large text' },
  'room': { ja: 'ルーム', en: 'Room' },
  'token': { ja: 'トークン', en: 'Token' },
  'class.locked': { ja: '先生がこのルームをロックしています: 今は変更できません', en: 'Locked by the teacher: no changes for now' },
  'class.spotlight': { ja: '先生がルーム {room} をクラス全員に表示しています', en: 'The teacher is showing room {room} to the class' },
  'class.spotlight.own': { ja: 'このルーム ({room}) がクラス全員に表示されています', en: 'This room ({room}) is shown to the class' },
  'class.follow': { ja: 'クラスに合わせる', en: 'Follow the class' },
  'teacher.title': { ja: '先生のページ', en: 'Teacher' },
  'teacher.class': { ja: 'クラス {name}', en: 'Class {name}' },
  'teacher.all': { ja: 'このサーバーのすべてのルーム', en: 'Every room of this server' },
  'teacher.signin': { ja: 'サインイン', en: 'Sign in' },
  'teacher.signin.go': { ja: 'サインイン', en: 'Sign in' },
  'teacher.token': { ja: '管理トークン', en: 'Admin token' },
  'teacher.no-admin': {
    ja: 'このサーバーは管理モードではありません。LITSTREAM_ADMIN_TOKEN を設定して起動してください (例: LITSTREAM_ADMIN_TOKEN=$(openssl rand -hex 16) litstream serve)',
    en: 'This server is not in admin mode: start it with LITSTREAM_ADMIN_TOKEN set (e.g. LITSTREAM_ADMIN_TOKEN=$(openssl rand -hex 16) litstream serve)',
  },
  'teacher.refused': { ja: 'トークンが違います', en: 'Token refused' },
  'teacher.slowed': { ja: '間違いが多すぎます: {s} 秒後にもう一度', en: 'Too many wrong tokens: try again in {s} s' },
  'teacher.actions': { ja: 'クラスへの操作', en: 'Class actions' },
  'teacher.select-all': { ja: 'すべて選択', en: 'Select all' },
  'teacher.preset': { ja: 'ステップ', en: 'Step' },
  'teacher.apply': { ja: '適用', en: 'Apply' },
  'teacher.patch': { ja: '任意の変更 (JSON マージパッチ)', en: 'Any change (JSON merge patch)' },
  'teacher.patch.bad': { ja: 'JSON として読めません', en: 'Not JSON' },
  'teacher.reset': { ja: '既定値に戻す', en: 'Reset' },
  'teacher.lock': { ja: 'ロック', en: 'Lock' },
  'teacher.unlock': { ja: 'ロック解除', en: 'Unlock' },
  'teacher.lock-all': { ja: '全員をロック', en: 'Lock all' },
  'teacher.unlock-all': { ja: '全員のロック解除', en: 'Unlock all' },
  'teacher.unspot': { ja: '全員への表示をやめる', en: 'End the spotlight' },
  'teacher.spot': { ja: '全員に表示', en: 'Spotlight' },
  'teacher.rooms': { ja: 'ルーム', en: 'Rooms' },
  'teacher.viewers': { ja: '視聴者', en: 'viewers' },
  'teacher.unchanged': { ja: '変更なし', en: 'never changed' },
  'teacher.changed': { ja: '{s} 秒前に変更', en: 'changed {s} s ago' },
  'teacher.protected': { ja: 'トークンあり', en: 'protected' },
  'teacher.locked': { ja: 'ロック中', en: 'locked' },
  'teacher.link.behind': { ja: '視聴者 {m} 人中 {n} 人が遅れています ({fps} fps)', en: '{n} of {m} viewers at {fps} fps' },
  'teacher.link.behind.rtt': { ja: '視聴者 {m} 人中 {n} 人が遅れています ({fps} fps, RTT {rtt} ms)', en: '{n} of {m} viewers at {fps} fps, RTT {rtt} ms' },
  'teacher.link.ok': { ja: '全員順調: 最も遅くて {fps} fps', en: 'every viewer keeps up: slowest {fps} fps' },
  'teacher.link.ok.rtt': { ja: '全員順調: 最も遅くて {fps} fps, RTT {rtt} ms', en: 'every viewer keeps up: slowest {fps} fps, RTT {rtt} ms' },
  'teacher.done': { ja: '完了', en: 'Done' },
  'teacher.applied': { ja: '{m} ルーム中 {n} ルームに適用', en: 'Applied to {n} of {m} rooms' },
  'teacher.refused-rooms': { ja: '適用されなかったルーム', en: 'not taken by' },
  'teacher.none-selected': { ja: 'ルームを選んでください', en: 'Select some rooms first' },
  'teacher.make': { ja: 'クラスを作る', en: 'Make a class' },
  'teacher.prefix': { ja: '名前', en: 'Name' },
  'teacher.count': { ja: '人数', en: 'Students' },
  'teacher.make.go': { ja: '作成', en: 'Make' },
  'teacher.sheet': { ja: 'クラス {name} の配布用シート', en: 'Class {name}: the sheet to hand out' },
  'teacher.sheet.once': { ja: 'トークンはこの一度だけ表示されます。印刷して配ってください。', en: 'The tokens are shown this once: print the sheet and hand it out.' },
  'teacher.print': { ja: '印刷', en: 'Print' },
  'teacher.shader': { ja: 'シェーダー', en: 'Shader' },
  'teacher.shader.title': { ja: 'クラスのシェーダー', en: "The class's shader" },
  'teacher.shader.hint': {
    ja: 'ソースを貼り付けるか、講義のものかルームのもの (タイルの「ソース」) から始めてください。配ると、クラスのすべてのルームがこのシェーダーで描画します。',
    en: "Paste a source, or start from the lecture's or from a room's (its tile's Source). Pushed, every room of the class draws with it.",
  },
  'teacher.shader.lecture': { ja: '講義のものから始める', en: "Start from the lecture's" },
  'teacher.shader.push': { ja: 'クラスに配る', en: 'Push to the class' },
  'teacher.shader.reset': { ja: 'クラスを講義のシェーダーに戻す', en: "Reset the class to the lecture's" },
  'teacher.shader.confirm-push': {
    ja: 'このシェーダーを{target}のすべてのルームに配りますか? 学生の画面はすぐに変わります。',
    en: 'Give this shader to every room of {target}? The students see it at once.',
  },
  'teacher.shader.confirm-reset': {
    ja: '{target}のすべてのルームを講義のシェーダーに戻しますか?',
    en: "Put every room of {target} back on the lecture's shader?",
  },
  'teacher.shader.target.class': { ja: 'クラス {name} ', en: 'class {name}' },
  'teacher.shader.target.all': { ja: 'このサーバー', en: 'this server' },
  'teacher.shader.checking': { ja: 'シェーダーを確認しています…', en: 'Checking the shader…' },
  'teacher.shader.refused': {
    ja: '配りませんでした: どのルームも変わっていません。',
    en: 'Not pushed: no room has changed.',
  },
  'teacher.shader.error': { ja: '{file} {line} 行目: {message}', en: '{file} line {line}: {message}' },
  'teacher.shader.error.file': { ja: '{file}: {message}', en: '{file}: {message}' },
  'teacher.tile.own': { ja: '独自のシェーダー: {files} · v{v}', en: 'own shader: {files} · v{v}' },
  'teacher.tile.failed': { ja: '{s} 秒前の試行は失敗: {error}', en: 'last try failed {s} s ago: {error}' },
  'teacher.tile.fallback': { ja: '講義のシェーダーに戻りました: {why}', en: "back on the lecture's shader: {why}" },
  'teacher.tile.source': { ja: 'ソース', en: 'Source' },
  'shader.origin.room': { ja: 'ルーム独自', en: "the room's own" },
  'shader.origin.lecture': { ja: '講義のもの', en: "the lecture's" },
  'shader.view.title': { ja: 'ルーム {room} のシェーダー (バージョン {v}, 読み取り専用)', en: 'The shader of room {room} (version {v}, read-only)' },
  'shader.view.file': { ja: '{file} — {origin}', en: '{file} — {origin}' },
  'shader.view.close': { ja: '閉じる', en: 'Close' },
  'shader.view.use': { ja: 'これをクラスのシェーダーの元にする', en: "Start the class's shader from this" },
  'shader.view.failed': { ja: 'シェーダーを読み込めません: {error}', en: 'Could not load the shader: {error}' },
  'spotlight.shader': { ja: 'ルーム {room} のシェーダー (バージョン {v})', en: 'The shader of room {room} (version {v})' },
  'load.title': { ja: 'サーバーの負荷', en: 'Server load' },
  'load.cores': { ja: 'CPU: {cores} コア中 {busy} コア使用', en: 'CPU: {busy} of {cores} cores busy' },
  'load.rooms': { ja: 'サーバーが描画中のルーム: {drawing} (視聴中 {watched})', en: 'Rooms the server draws: {drawing} ({watched} watched)' },
  'load.behind': {
    ja: 'サーバーが追いついていません: {n} ルームが目標の fps を下回っています',
    en: 'The server cannot keep up: {n} rooms render below their fps',
  },
  'load.offer': { ja: 'ブラウザーで描画する', en: 'Draw in the browsers' },
  'load.switch': { ja: '描画する場所 (クラス全体)', en: 'Who draws (the whole class)' },
  'load.still': { ja: '静止', en: 'still' },
  'load.by-server': { ja: 'サーバーが描画', en: 'drawn by the server' },
  'load.by-browser': { ja: 'ブラウザーが描画', en: 'drawn in the browsers' },
  'token.refused': { ja: 'トークンが違います: このルームは変更できません', en: 'Token refused: this room stays read-only' },
  'state.connecting': { ja: '接続中…', en: 'Connecting…' },
  'state.live': { ja: 'ライブ', en: 'Live' },
  'state.reconnecting': { ja: '再接続中…', en: 'Reconnecting…' },
  'state.retry': { ja: '{s} 秒後に再接続', en: 'Retrying in {s} s' },
  'state.mjpeg': { ja: 'MJPEG 表示', en: 'MJPEG stream' },
  'state.offline': { ja: 'サーバーに接続できません', en: 'Server unreachable' },
  'view.label': { ja: 'サーバーで描画されたシーン', en: 'The scene, rendered on the server' },
  'view.label.browser': { ja: 'ブラウザーで描画されたシーン', en: 'The scene, rendered in this browser' },
  'render.label': { ja: '描画する場所', en: 'Rendered by' },
  'render.server': { ja: 'サーバー', en: 'Server' },
  'render.browser': { ja: 'ブラウザー', en: 'Browser' },
  'render.compare': { ja: '比較', en: 'Compare' },
  'render.auto': { ja: '自動', en: 'Auto' },
  'render.class.cannot': {
    ja: 'クラスはブラウザーで描画する設定ですが、このページでは描画できません',
    en: 'The class is drawn in the browsers, but this page cannot draw',
  },
  'render.fallback.no-webgl2': {
    ja: 'このブラウザーでは WebGL 2 が使えません。サーバーの映像を表示します',
    en: 'This browser has no WebGL 2: showing the server’s frames',
  },
  'render.fallback.shader': {
    ja: 'シェーダーをコンパイルできません。サーバーの映像を表示します',
    en: 'A shader does not compile here: showing the server’s frames',
  },
  'render.fallback.resource': {
    ja: 'メッシュかテクスチャを読み込めません。サーバーの映像を表示します',
    en: 'A mesh or texture could not be loaded: showing the server’s frames',
  },
  'render.fallback.lost': {
    ja: 'WebGL のコンテキストが失われました。サーバーの映像を表示します',
    en: 'The WebGL context was lost: showing the server’s frames',
  },
  'render.fallback.server': {
    ja: 'サーバーがブラウザー描画に対応していません。サーバーの映像を表示します',
    en: 'The server sends no frame states: showing the server’s frames',
  },
  'render.fallback.mjpeg': {
    ja: 'WebSocket が使えないため、ブラウザーでは描画できません',
    en: 'No WebSocket (MJPEG stream): the browser cannot draw the scene',
  },
  'compare.title': { ja: 'サーバーとブラウザーの比較', en: 'Server and browser compared' },
  'compare.server': { ja: 'サーバー (frame.png)', en: 'Server (frame.png)' },
  'compare.browser': { ja: 'ブラウザー (WebGL 2)', en: 'Browser (WebGL 2)' },
  'compare.diff': { ja: '差 (赤: 3/255 を超える)', en: 'Difference (red: over 3/255)' },
  'compare.psnr': { ja: 'PSNR', en: 'PSNR' },
  'compare.off': { ja: '3/255 を超える画素', en: 'pixels off by over 3/255' },
  'compare.changed': { ja: 'パラメータが変わりました。次のフレームで比較します', en: 'The parameters changed; comparing the next frame' },
  'compare.size': { ja: '大きさが違います', en: 'The two frames differ in size' },
  'compare.failed': { ja: 'サーバーのフレームを取得できません', en: 'Cannot fetch the server’s frame' },
  'compare.shader': { ja: 'シェーダーが変わりました。次のフレームで比較します', en: 'The room’s shader changed; comparing the next frame' },
  'render.side': { ja: '講義と並べる', en: 'Side by side' },
  'render.fallback.room-shader': {
    ja: 'このルームのシェーダーはこのブラウザーではコンパイルできません。サーバーの映像を表示します',
    en: 'This room’s shader does not compile in this browser: showing the server’s frames',
  },
  'side.title': { ja: 'このルームのシェーダーと講義のシェーダー', en: 'This room’s shader beside the lecture’s' },
  'side.room': { ja: 'このルームのシェーダー (バージョン {version})', en: 'This room’s shader (version {version})' },
  'side.lecture': { ja: '講義のシェーダー (shaders/ の lighting.glsl と deform.glsl)', en: 'The lecture’s shader (lighting.glsl and deform.glsl of shaders/)' },
  'side.same': { ja: '同じフレーム状態から同じ時刻をブラウザーで描画', en: 'Both drawn by this browser from the same frame state, at the same time' },
  'view.waiting': { ja: '映像を待っています…', en: 'Waiting for frames…' },
  'view.paused': { ja: '一時停止中', en: 'Paused' },
  'view.reduced': { ja: '画質を下げています: 回線が遅いため', en: 'Reduced quality: slow link' },
  'stats.fps': { ja: 'フレーム/秒', en: 'fps' },
  'stats.latency': { ja: '変更→表示', en: 'change→frame' },
  'stats.frame': { ja: '1 フレーム', en: 'per frame' },
  'stats.bandwidth': { ja: '帯域', en: 'bandwidth' },
  'stats.resolution': { ja: '解像度', en: 'resolution' },
  'stats.viewers': { ja: '視聴者', en: 'viewers' },
  'stats.version': { ja: '版', en: 'version' },
  'stats.draw': { ja: '描画時間', en: 'draw time' },
  'btn.play': { ja: '再生', en: 'Play' },
  'btn.pause': { ja: '一時停止', en: 'Pause' },
  'btn.snapshot': { ja: 'スナップショット', en: 'Snapshot' },
  'btn.save-page': { ja: 'ページとして保存', en: 'Save as a page' },
  'btn.save-page.title': { ja: 'このルームのシーンとシェーダーを 1 つの HTML ファイルに保存します (ネットワークなしで開けます。レポートの提出用)', en: "Saves this room's scene and shader as one HTML file that opens with no network (to hand in the report)" },
  'savepage.caption': { ja: 'ルーム {room} · {date} に保存 · 照明: {lighting} · 変形: {deform} · シェーダー 第 {version} 版', en: 'Room {room} · saved {date} · lighting: {lighting} · deformation: {deform} · shader version {version}' },
  'savepage.own': { ja: '自作', en: 'own' },
  'savepage.lecture': { ja: '講義のもの', en: "the lecture's" },
  'savepage.frozen': { ja: 't = {t} 秒で静止', en: 'still at t = {t} s' },
  'savepage.failed': { ja: 'このブラウザーではこのルームのシェーダーで描画できません:', en: "This browser cannot draw the room with its shader:" },
  'btn.fullscreen': { ja: '全画面', en: 'Full screen' },
  'presets.title': { ja: '演習のステップ', en: 'Exercise steps' },
  'presets.hint': {
    ja: '押すと同じルームの全員の画面が変わります。3 行は組み合わせられます。',
    en: 'Everyone in the room sees the change; the three rows combine.',
  },
  'presets.terms': { ja: '光の項', en: 'Light terms' },
  'presets.shininess': { ja: '光沢度', en: 'Shininess' },
  'presets.shading': { ja: 'シェーディング', en: 'Shading' },
  'shader.title': { ja: 'シェーダー', en: 'Shader' },
  'shader.fold': { ja: 'シェーダーパネルを開く・閉じる', en: 'Show or hide the Shader panel' },
  'shader.loading': { ja: 'ルームのシェーダーを読み込み中…', en: 'Loading the room’s shader…' },
  'shader.load-failed': { ja: 'ルームのシェーダーを読めません ({error})。再接続のときにもう一度読みます', en: 'Cannot read the room’s shader ({error}); it is read again on reconnecting' },
  'shader.live': { ja: 'ルームはこのシェーダーで描画しています (版 {version}, {origin})', en: 'Live: the room draws with this shader (version {version}, {origin})' },
  'shader.origin.lecture': { ja: '講義のもの', en: 'the lecture’s' },
  'shader.origin.room': { ja: 'ルーム独自', en: 'the room’s own' },
  'shader.edited': { ja: '編集中: まだ適用していません (Ctrl+Enter で適用)', en: 'Edited, not applied yet (Ctrl+Enter applies)' },
  'shader.applying': { ja: 'サーバーで確認して適用しています…', en: 'The server checks and applies it…' },
  'shader.applied': { ja: '適用しました: ルームはこのシェーダーで描画しています (版 {version})', en: 'Applied: the room draws with it now (version {version})' },
  'shader.refused': {
    ja: '適用されませんでした (エラー {n} 件)。ルームは最後にうまくいったシェーダー (版 {version}) で描画を続けています',
    en: 'Not applied (errors: {n}): the room keeps drawing the last good shader (version {version})',
  },
  'shader.refused.why': {
    ja: '適用されませんでした: {why}。ルームは最後にうまくいったシェーダー (版 {version}) で描画を続けています',
    en: 'Not applied: {why}. The room keeps drawing the last good shader (version {version})',
  },
  'shader.unchanged': { ja: '変更はありません: エディターはルームのシェーダー (版 {version}) と同じです', en: 'Nothing to apply: the editors hold the room’s shader (version {version})' },
  'shader.params-only': { ja: 'シェーダーは同じです。パラメータを変えました: {patch}', en: 'The shader is the same; set {patch}' },
  'shader.rate': { ja: '変更が多すぎます。少し待ってもう一度適用してください', en: 'Too many changes at once: apply again in a moment' },
  'shader.no-answer': { ja: 'サーバーから返事がありません。もう一度適用してください', en: 'No answer from the server: apply again' },
  'shader.unreachable': { ja: 'サーバーに届きません ({error})', en: 'The server cannot be reached ({error})' },
  'shader.offer': { ja: 'ほかの人がルームのシェーダーを変えました (版 {version})。あなたの編集はそのままです', en: 'Someone else changed the room’s shader (version {version}); your edits are kept' },
  'shader.load-room': { ja: 'ルームの版を読み込む', en: 'Load the room’s version' },
  'shader.fallback': { ja: '見張り役が講義のシェーダーに戻しました: {why}', en: 'The watchdog put the room back on the lecture’s shader: {why}' },
  'shader.presets': { ja: '出発点', en: 'Start from' },
  'shader.presets.lecture': { ja: '講義のステップ', en: 'The lecture’s steps' },
  'shader.presets.beyond': { ja: '講義の先へ', en: 'Beyond the lecture' },
  'shader.preset.load': { ja: 'エディターに入れる', en: 'Put in the editor' },
  'shader.preset.params': { ja: '適用するとパラメータも変わります: {patch}', en: 'Apply also sets {patch}' },
  'shader.preset.loaded': { ja: '「{title}」をエディターに入れました。適用すると反映されます (Ctrl+Z で元に戻せます)', en: '“{title}” is in the editor: Apply makes it live (Ctrl+Z undoes it)' },
  'shader.keys': {
    ja: 'Tab: 字下げ · Shift+Tab: 字下げを戻す · Esc の後 Tab: エディターから出る · Ctrl+Enter (Mac: ⌘+Enter): 適用',
    en: 'Tab indents · Shift+Tab unindents · Esc then Tab leaves the editor · Ctrl+Enter (Mac: ⌘+Enter) applies',
  },
  'shader.apply': { ja: '適用', en: 'Apply' },
  'shader.reset': { ja: '講義のシェーダーに戻す', en: 'Reset to the lecture’s' },
  'shader.reset.confirm': {
    ja: 'ルームのシェーダーを講義のものに戻しますか? エディターの文は講義のものになります (Ctrl+Z で戻せます)',
    en: 'Put the room back on the lecture’s shader? The editors get the lecture’s files (Ctrl+Z brings yours back)',
  },
  'shader.diff.show': { ja: '講義との差分', en: 'Show the difference' },
  'shader.diff.summary': { ja: '講義の {file} から: {added} 行追加, {removed} 行削除', en: 'Against the lecture’s {file}: lines added {added}, removed {removed}' },
  'shader.diff.none': { ja: '講義の {file} と同じです', en: 'The same as the lecture’s {file}' },
  'shader.diff.added': { ja: '追加', en: 'added' },
  'shader.diff.removed': { ja: '削除', en: 'removed' },
  'shader.diff.skipped': { ja: '… 変更のない {n} 行 …', en: '… {n} unchanged lines …' },
  'shader.diff.loading': { ja: '講義の {file} を読み込み中…', en: 'Reading the lecture’s {file}…' },
  'shader.diff.failed': { ja: '講義の {file} を読めません', en: 'Cannot read the lecture’s {file}' },
  'shader.errors': { ja: 'エラー (押すとその行へ)', en: 'Errors (press one to go to its line)' },
  'shader.error.line': { ja: '{file} {line} 行目', en: '{file} line {line}' },
  'shader.error.column': { ja: '{file} {line} 行目 {column} 文字目', en: '{file} line {line}, column {column}' },
  'shader.error.whole': { ja: '{file} 全体', en: '{file} as a whole' },
  'shader.tab.errors': { ja: 'エラー {n}', en: 'errors: {n}' },
  'controls.title': { ja: 'パラメータ', en: 'Parameters' },
  'controls.loading': { ja: 'スキーマを読み込み中…', en: 'Loading the schema…' },
  'controls.reset': { ja: '既定値', en: 'Default' },
  'keys.hint': {
    ja: 'キーボード: F 全画面 · S スナップショット · Space 再生/一時停止 · Tab で操作',
    en: 'Keys: F full screen · S snapshot · Space play/pause · Tab through the controls',
  },
  'skip': { ja: 'パラメータへ移動', en: 'Skip to the parameters' },
  'error.server': { ja: 'サーバーが拒否しました', en: 'The server refused' },
  'error.render': { ja: 'ブラウザー描画', en: 'Browser rendering' },
  'error.schema': { ja: 'スキーマを読めません。再試行します…', en: 'Cannot read the schema; retrying…' },
  'group.scene': { ja: 'シーン', en: 'Scene' },
  'group.light': { ja: '光源', en: 'Light' },
  'group.material': { ja: '材質', en: 'Material' },
  'group.animation': { ja: 'アニメーション', en: 'Animation' },
  'group.camera': { ja: 'カメラ', en: 'Camera' },
  'group.stream': { ja: '配信', en: 'Stream' },
  'group.render': { ja: '描画', en: 'Rendering' },
};

/** Japanese words for enum values the lecture uses; anything else is shown as it is. */
export const ENUM_TITLES = {
  vertex: { ja: '頂点ごと (vertex)', en: 'per vertex' },
  fragment: { ja: 'ピクセルごと (fragment)', en: 'per fragment' },
  phong: { ja: 'Phong (r·v)', en: 'Phong (r·v)' },
  blinn: { ja: 'Blinn-Phong (n·h)', en: 'Blinn-Phong (n·h)' },
  sphere: { ja: '球', en: 'sphere' },
  cube: { ja: '立方体', en: 'cube' },
  torus: { ja: 'トーラス', en: 'torus' },
  spiral: { ja: 'らせん', en: 'spiral' },
  checker: { ja: '市松模様', en: 'checker' },
  white: { ja: '白', en: 'white' },
};

const STORAGE_KEY = 'litstream.lang';
const LANGS = ['ja', 'en', 'both'];

export function initialLanguage(storage, navigatorLanguage) {
  const saved = safeGet(storage, STORAGE_KEY);
  if (LANGS.includes(saved)) return saved;
  return String(navigatorLanguage || '').toLowerCase().startsWith('ja') ? 'ja' : 'both';
}

export function saveLanguage(storage, lang) {
  safeSet(storage, STORAGE_KEY, lang);
}

/** The primary and (in "both" mode) secondary text for a {ja, en} pair. */
export function pick(pair, lang) {
  const ja = pair.ja ?? pair.en ?? '';
  const en = pair.en ?? pair.ja ?? '';
  if (lang === 'en') return { primary: en, secondary: '' };
  if (lang === 'ja') return { primary: ja, secondary: '' };
  return { primary: ja, secondary: en === ja ? '' : en };
}

/** One string for places that take plain text (title, aria-label, status). */
export function text(key, lang, vars = {}) {
  const pair = STRINGS[key] ?? { en: key };
  const { primary, secondary } = pick(pair, lang);
  const s = secondary ? `${primary} / ${secondary}` : primary;
  return s.replace(/\{(\w+)\}/g, (_, k) => String(vars[k] ?? ''));
}

/** Fills an element with a primary text and, in "both" mode, a smaller secondary one. */
export function fill(el, pair, lang) {
  const { primary, secondary } = pick(pair, lang);
  el.replaceChildren(primary);
  if (secondary) {
    const small = document.createElement('span');
    small.className = 'alt-lang';
    small.lang = 'en';
    small.textContent = secondary;
    el.append(' ', small);
  }
}

/** Re-translates every element marked data-i18n="key". */
export function translatePage(root, lang) {
  document.documentElement.lang = lang === 'en' ? 'en' : 'ja';
  for (const el of root.querySelectorAll('[data-i18n]')) {
    const pair = STRINGS[el.dataset.i18n];
    if (pair) fill(el, pair, lang);
  }
  for (const el of root.querySelectorAll('[data-i18n-title]')) {
    el.title = text(el.dataset.i18nTitle, lang);
  }
  for (const el of root.querySelectorAll('[data-i18n-aria]')) {
    el.setAttribute('aria-label', text(el.dataset.i18nAria, lang));
  }
}

export function safeGet(storage, key) {
  try { return storage?.getItem(key) ?? null; } catch { return null; }
}

export function safeSet(storage, key, value) {
  try { storage?.setItem(key, value); } catch { /* private mode: not remembered */ }
}
