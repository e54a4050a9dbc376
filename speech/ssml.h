// The SSML mien passes to a TTS engine: a small subset of SSML 1.1 (W3C Recommendation, 2010),
// checked before synthesis because espeak-ng reads past its buffers on some other elements
// (<audio src=...>).
//
//   <speak [xml:lang version xmlns]>       the document
//   <break [time="500ms" strength]/>       a pause
//   <prosody [rate pitch volume]>          speed, pitch and loudness of the text inside
//   <emphasis [level]>                     stress
//   <mark name="..."/>                     a named point
//
// Attribute values are SSML 1.1's: break time "N s" or "N ms" up to 10 s (as a [pause] mark),
// strength none ... x-strong; prosody rate x-slow ... x-fast, default or N% (N <= 1000), pitch
// x-low ... x-high, default or [+-]N% / Hz / st, volume silent ... x-loud, default or [+-]N dB / %;
// emphasis level strong, moderate, none or reduced; a mark name of at most 256 bytes.
// Text may hold the entities &amp; &lt; &gt; &quot; &apos; and numeric references (&#233;).
// Comments, processing instructions, DOCTYPEs and CDATA are rejected, as is any other element or
// attribute.
#pragma once

#include <string_view>

namespace mien::speech {

// Throws InputError "where(): SSML ..., expected ... but got ..." when `ssml` uses anything above
// does not list, or a tag or entity is not closed.
void checkSsml(std::string_view ssml, std::string_view where);

}  // namespace mien::speech
